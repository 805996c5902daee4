#pragma once
// Vestibular model for evaluating motion cues (not used in the control path).
//
// Semicircular canals, per axis i (roll, pitch, yaw), input angular velocity w_i:
//     w_hat / w = tau_L,i tau_a s^2 / ((tau_L,i s + 1)(tau_s s + 1)(tau_a s + 1))
//   = [tau_L tau_a s^2 / (tau_L tau_a s^2 + (tau_L + tau_a) s + 1)] * [1 / (tau_s s + 1)]
//   (Telban & Cardullo form; tau_L the long canal constant 6.1/5.3/10.2 s, tau_s 0.1 s,
//   adaptation tau_a 30 s; mid-band gain ~1, a sustained rate is felt to die away.)
// Otoliths, every axis, input specific-force deviation from rest df = f - (0, 0, -g):
//     f_hat / df = K (tau_a s + 1) / ((tau_L s + 1)(tau_s s + 1))
//   = (K tau_a s + K) / (tau_L tau_s s^2 + (tau_L + tau_s) s + 1)
//   (K 0.4, tau_a 13.2 s, tau_L 5.33 s, tau_s 0.66 s; DC gain K, mid-band ~K tau_a / tau_L.)
// The otoliths cannot tell tilt from acceleration: that is what tilt coordination exploits.
// Discretised like the washout (filters.hpp: bilinear, prewarped at each section's corner).
// The same model is applied to the boat's cue and to the platform's commanded motion, so the
// two perceived signals can be compared (evaluate.hpp).

#include <array>

#include "wavecue/cueing/config.hpp"
#include "wavecue/cueing/filters.hpp"

namespace wavecue::cueing {

struct Perception {
  std::array<double, 3> f_m_s2{};   // perceived specific force deviation from rest, H axes
  std::array<double, 3> w_rad_s{};  // perceived angular velocity, H axes
};

class VestibularModel {
 public:
  VestibularModel(const VestibularConfig& cfg, double sample_period_s);
  /// f: specific force (absolute, at rest (0,0,-g)); w: angular velocity. noexcept, no alloc.
  Perception step(const std::array<double, 3>& f, const std::array<double, 3>& w) noexcept;
  void reset() noexcept;

 private:
  std::array<Biquad, 3> canal_a_, canal_b_, otolith_;
};

}  // namespace wavecue::cueing
