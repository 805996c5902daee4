// GerstnerSea::from_state: wave components drawn from a Pierson-Moskowitz or JONSWAP spectrum
// (formulas in sea.hpp). Load time only.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "wavecue/physics/sea.hpp"

namespace wavecue::physics {

namespace {

// splitmix64: a fixed, portable generator (std distributions differ between libraries, and
// the same seed must give the same sea on every machine and in the image generator).
struct Rng {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
};

double pm(double w, double hs, double wp) {
  const double r = wp / w;
  return 5.0 / 16.0 * hs * hs * std::pow(wp, 4) / std::pow(w, 5) * std::exp(-1.25 * r * r * r * r);
}

double jonswap_factor(double w, double wp, double gamma) {
  const double sigma = w <= wp ? 0.07 : 0.09;
  const double d = (w - wp) / (sigma * wp);
  return std::pow(gamma, std::exp(-0.5 * d * d));
}

}  // namespace

GerstnerSea GerstnerSea::from_state(const SeaState& st, int height_iterations) {
  auto bad = [](const std::string& m) { throw std::invalid_argument("sea state: " + m); };
  if (!(st.hs_m > 0.0 && st.hs_m <= 20.0)) bad("Hs must be in (0, 20] m");
  if (!(st.tp_s >= 0.5 && st.tp_s <= 30.0)) bad("Tp must be in [0.5, 30] s");
  if (st.components < 1 || st.components > static_cast<int>(kMaxComponents))
    bad("components must be 1.." + std::to_string(kMaxComponents));
  if (!(st.steepness_q >= 0.0 && st.steepness_q <= 1.0)) bad("steepness Q must be in [0, 1]");
  if (!(st.gamma >= 1.0 && st.gamma <= 10.0)) bad("gamma must be in [1, 10]");
  if (!(st.spreading_s >= 0.0 && st.spreading_s <= 1000.0)) bad("spreading_s must be in [0, 1000]");
  if (!(st.omega_min_factor > 0.0 && st.omega_min_factor < 1.0 && st.omega_max_factor > 1.0 &&
        st.omega_max_factor <= 10.0))
    bad("omega factors must satisfy 0 < min < 1 < max <= 10");
  if (!std::isfinite(st.mean_direction_rad)) bad("mean direction is not finite");

  const double wp = 2.0 * std::numbers::pi / st.tp_s;
  const bool jonswap = st.spectrum == Spectrum::Jonswap;
  // JONSWAP normalisation: the shape gamma^r adds energy; scale it back so m0 = Hs^2/16.
  double norm = 1.0;
  if (jonswap) {
    const int steps = 40000;
    const double lo = 0.1 * wp, hi = 20.0 * wp, dw = (hi - lo) / steps;
    double m_pm = 0.0, m_j = 0.0;
    for (int i = 0; i < steps; ++i) {
      const double w = lo + (i + 0.5) * dw;
      const double s = pm(w, st.hs_m, wp);
      m_pm += s;
      m_j += s * jonswap_factor(w, wp, st.gamma);
    }
    norm = m_pm / m_j;
  }
  auto spectrum = [&](double w) {
    const double s = pm(w, st.hs_m, wp);
    return jonswap ? s * jonswap_factor(w, wp, st.gamma) * norm : s;
  };

  Rng rng{st.seed * 0x2545F4914F6CDD1Dull + 0x1234567ull};
  const int n = st.components;
  const double w_lo = st.omega_min_factor * wp, w_hi = st.omega_max_factor * wp;
  const double dw = (w_hi - w_lo) / n;
  std::vector<WaveComponent> comps(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    WaveComponent& c = comps[static_cast<std::size_t>(i)];
    const double w = w_lo + (i + 0.5) * dw + (rng.uniform() - 0.5) * 0.5 * dw;
    const double a = std::sqrt(2.0 * spectrum(w) * dw);
    const double k = w * w / kGravity_m_s2;  // deep water
    double dir = st.mean_direction_rad;
    if (st.spreading_s > 0.0) {
      // Rejection sampling of D(a) ~ cos^(2s)(a/2), a in (-pi, pi] (bounded: 10000 tries).
      for (int tries = 0; tries < 10000; ++tries) {
        const double d = (rng.uniform() * 2.0 - 1.0) * std::numbers::pi;
        if (rng.uniform() <= std::pow(std::cos(0.5 * d), 2.0 * st.spreading_s)) {
          dir += d;
          break;
        }
      }
    }
    c.amplitude_m = a;
    c.kx_rad_m = k * std::cos(dir);
    c.ky_rad_m = k * std::sin(dir);
    c.omega_rad_s = w;
    c.phase_rad = rng.uniform() * 2.0 * std::numbers::pi;
    c.steepness = (a > 0.0) ? std::min(1.0, st.steepness_q / (k * a * n)) : 0.0;
  }
  return GerstnerSea(comps, height_iterations);
}

}  // namespace wavecue::physics
