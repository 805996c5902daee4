// Reads a `sea:` mapping (docs/sea_hull.md lists the keys). Load time only.
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "wavecue/config/node.hpp"
#include "wavecue/physics/sea.hpp"

namespace wavecue::physics {

namespace {

Eigen::Vector3d vec3(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

}  // namespace

std::shared_ptr<Sea> load_sea(const config::Node& s) {
  const std::string model = s.choice("model", {"flat", "gerstner"});
  const Eigen::Vector3d wind = vec3(s.vec_or<3>("wind_m_s", {0, 0, 0}, -80.0, 80.0));
  const Eigen::Vector3d current = vec3(s.vec_or<3>("current_m_s", {0, 0, 0}, -10.0, 10.0));
  if (model == "flat") return std::make_shared<FlatSea>(wind, current);

  const int iterations = static_cast<int>(s.integer_or("height_iterations", 2, 0, 4));
  const bool has_state = s.has("state"), has_list = s.has("components");
  if (has_state == has_list)
    s.fail(has_state ? "components" : "state",
           "a gerstner sea needs exactly one of `state:` (a spectrum) or `components:` (a list)");
  std::shared_ptr<GerstnerSea> sea;
  if (has_state) {
    const config::Node st = s.child("state");
    SeaState ss;
    ss.spectrum = st.choice("spectrum", {"pierson_moskowitz", "jonswap"}) == "jonswap"
                      ? Spectrum::Jonswap
                      : Spectrum::PiersonMoskowitz;
    ss.hs_m = st.number("hs_m", 0.001, 20.0);
    if (st.has("tp_s")) {
      ss.tp_s = st.number("tp_s", 0.5, 30.0);
    } else {
      // Fully developed PM (alpha = 0.0081): Hs = 4 sqrt(alpha/5) g / wp^2.
      const double wp = std::sqrt(4.0 * std::sqrt(0.0081 / 5.0) * kGravity_m_s2 / ss.hs_m);
      ss.tp_s = 2.0 * std::numbers::pi / wp;
    }
    ss.gamma = st.number_or("gamma", 3.3, 1.0, 10.0);
    ss.mean_direction_rad = deg_to_rad(st.number_or("mean_direction_deg", 0.0, -360.0, 360.0));
    ss.spreading_s = st.number_or("spreading_s", 0.0, 0.0, 1000.0);
    ss.components = static_cast<int>(
        st.integer_or("components", 32, 1, static_cast<std::int64_t>(GerstnerSea::kMaxComponents)));
    ss.seed = static_cast<std::uint64_t>(st.integer_or("seed", 1, 0, 1'000'000'000));
    ss.steepness_q = st.number_or("steepness_q", 0.5, 0.0, 1.0);
    ss.omega_min_factor = st.number_or("omega_min_factor", 0.6, 0.1, 0.99);
    ss.omega_max_factor = st.number_or("omega_max_factor", 3.0, 1.01, 10.0);
    try {
      sea = std::make_shared<GerstnerSea>(GerstnerSea::from_state(ss, iterations));
    } catch (const std::invalid_argument& e) {
      st.fail("hs_m", e.what());
    }
  } else {
    std::vector<WaveComponent> comps;
    for (const config::Node& c : s.items("components", 1, GerstnerSea::kMaxComponents)) {
      WaveComponent w;
      w.amplitude_m = c.number("amplitude_m", 0.0, 20.0);
      const double lambda = c.number("wavelength_m", 0.05, 2000.0);
      const double dir = deg_to_rad(c.number_or("direction_deg", 0.0, -360.0, 360.0));
      const double k = 2.0 * std::numbers::pi / lambda;
      w.kx_rad_m = k * std::cos(dir);
      w.ky_rad_m = k * std::sin(dir);
      w.omega_rad_s = c.has("period_s") ? 2.0 * std::numbers::pi / c.number("period_s", 0.1, 100.0)
                                        : std::sqrt(kGravity_m_s2 * k);
      w.phase_rad = deg_to_rad(c.number_or("phase_deg", 0.0, -360.0, 360.0));
      w.steepness = c.number_or("steepness", 0.0, 0.0, 1.0);
      comps.push_back(w);
    }
    try {
      sea = std::make_shared<GerstnerSea>(comps, iterations);
    } catch (const std::invalid_argument& e) {
      s.fail("components", e.what());
    }
  }
  sea->set_wind_W(wind);
  sea->set_current_W(current);
  return sea;
}

std::shared_ptr<Sea> load_sea_file(const std::string& path) {
  const config::Node root = config::Node::load_file(path);
  auto sea = load_sea(root.child("sea"));
  root.finish();
  return sea;
}

}  // namespace wavecue::physics
