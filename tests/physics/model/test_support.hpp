#pragma once
// Helpers for the boat-model tests: the shipped config, boxes of cubes, quick runs.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "wavecue/physics/boat.hpp"
#include "wavecue/physics/hull.hpp"
#include "wavecue/physics/maneuver.hpp"
#include "wavecue/physics/sea.hpp"

namespace wavecue::physics::testing {

inline std::string brio_path() { return source_dir() + "/config/boat/brio620.yaml"; }

inline BoatConfig brio() { return load_boat_file(brio_path()); }

/// The shipped boat's YAML with the crew moved to (crew_kg, crew_x_m) and the engine trimmed to
/// trim_deg, edited as text so the loader validates it like the real file (throws if the
/// shipped file no longer has the lines it edits).
inline std::string loaded_brio_yaml(double crew_kg, double crew_x_m, double trim_deg) {
  std::ifstream f(brio_path());
  std::stringstream ss;
  ss << f.rdbuf();
  std::string y = ss.str();
  auto rep = [&](const std::string& a, const std::string& b) {
    const auto p = y.find(a);
    if (p == std::string::npos) throw std::runtime_error("not in the shipped boat: " + a);
    y.replace(p, a.size(), b);
  };
  char crew[160];
  std::snprintf(crew, sizeof crew, "{name: crew, mass_kg: %.1f, position_m: [%.3f, 0.0, -0.7]}",
                crew_kg, crew_x_m);
  rep("{name: crew, mass_kg: 160, position_m: [3.0, 0.0, -0.7]}", crew);
  rep("thrust_trim_deg: 4 ", "thrust_trim_deg: " + std::to_string(trim_deg) + " ");
  return y;
}

/// A solid box nx*ny*nz cubes of edge a, one density, B origin at the bottom centre of the
/// aft face (like a hull); helix cube at the aft bottom centre.
inline BoatConfig box_boat(int nx, int ny, int nz, double a, double density_kg_m3) {
  BoatConfig c = brio();  // engine, forces, limits from the shipped file
  std::vector<std::array<std::int32_t, 3>> ijk;
  std::vector<std::uint8_t> reg;
  for (int i = 0; i < nx; ++i)
    for (int j = -ny / 2; j < ny - ny / 2; ++j)
      for (int k = -nz; k < 0; ++k) {
        ijk.push_back({i, j, k});
        reg.push_back(0);
      }
  c.hull = HullCubes::from_lattice(a, ijk, reg, {{"box", density_kg_m3, true}}, {},
                                   Eigen::Vector3d(0.0, 0.0, -0.5 * a));
  c.initial = InitialState{};
  return c;
}

/// Runs n steps with a fixed helm; returns false if any step was refused.
inline bool run(BoatModel& b, const Helm& h, int n) {
  for (int i = 0; i < n; ++i)
    if (!b.step(h, kNsPerMs).ok()) return false;
  return true;
}

/// Pitch and heave at full throttle in calm water (the porpoising measurement): the boat floats
/// 5 s, runs 30 s at full throttle, then over the next 10 s (30-40 s after the throttle opens)
/// gives the mean speed and pitch and the pitch and heave peak-to-peak; with `late`, also the
/// pitch peak-to-peak 20 s later (50-60 s: a decaying transient has died out there, a porpoising
/// boat still oscillates). `forces` is the breakdown when the window starts. All zero and
/// ok false if a step is refused.
struct FullThrottlePitch {
  bool ok = false;
  double kn = 0, mean_deg = 0, p2p_deg = 0, heave_p2p_m = 0, p2p_late_deg = 0;
  ForceBreakdown forces{};
};
inline FullThrottlePitch full_throttle_pitch(const BoatConfig& c, bool late = false) {
  FlatSea sea;
  BoatModel b(c, sea);
  const FullThrottlePitch failed;
  if (!run(b, {}, 5000) || !run(b, {1.0, 0.0}, 30000)) return failed;
  FullThrottlePitch r;
  r.forces = b.state().forces;
  double lo = 1e9, hi = -1e9, zlo = 1e9, zhi = -1e9, sum = 0, v = 0;
  for (int i = 0; i < 10000; ++i) {
    if (!b.step({1.0, 0.0}, kNsPerMs).ok()) return failed;
    const double p = rad_to_deg(b.state().pitch_rad()), z = b.state().p_WB.z();
    lo = std::min(lo, p);
    hi = std::max(hi, p);
    zlo = std::min(zlo, z);
    zhi = std::max(zhi, z);
    sum += p;
    v += b.state().speed_m_s() / kKnot_m_s;
  }
  r.kn = v / 10000.0;
  r.mean_deg = sum / 10000.0;
  r.p2p_deg = hi - lo;
  r.heave_p2p_m = zhi - zlo;
  r.ok = true;
  if (!late) return r;
  if (!run(b, {1.0, 0.0}, 10000)) return failed;
  lo = 1e9;
  hi = -1e9;
  for (int i = 0; i < 10000; ++i) {
    if (!b.step({1.0, 0.0}, kNsPerMs).ok()) return failed;
    const double p = rad_to_deg(b.state().pitch_rad());
    lo = std::min(lo, p);
    hi = std::max(hi, p);
  }
  r.p2p_late_deg = hi - lo;
  return r;
}

/// Nothing dissipates and no hydrodynamic pressure but buoyancy: no face drag, no friction, no
/// planing strips (so no added mass either).
inline void no_drag(BoatConfig& c) {
  c.forces.air_drag = {0, 0, 0};
  c.forces.water_drag = {0, 0, 0};
  c.forces.friction = false;
  c.forces.planing = false;
}

}  // namespace wavecue::physics::testing
