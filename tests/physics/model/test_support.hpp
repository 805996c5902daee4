#pragma once
// Helpers for the boat-model tests: the shipped config, boxes of cubes, quick runs.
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

/// Nothing dissipates and no hydrodynamic pressure but buoyancy: no face drag, no friction, no
/// planing strips (so no added mass either).
inline void no_drag(BoatConfig& c) {
  c.forces.air_drag = {0, 0, 0};
  c.forces.water_drag = {0, 0, 0};
  c.forces.friction = false;
  c.forces.planing = false;
}

}  // namespace wavecue::physics::testing
