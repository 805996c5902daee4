#include "wavecue/cueing/vestibular.hpp"

#include <cmath>

#include "wavecue/core/conventions.hpp"

namespace wavecue::cueing {

VestibularModel::VestibularModel(const VestibularConfig& c, double T) {
  for (std::size_t i = 0; i < 3; ++i) {
    const double tl = c.canal_tau_l_s[i], ta = c.canal_tau_a_s;
    canal_a_[i] = Biquad::bilinear({tl * ta, 0.0, 0.0}, {tl * ta, tl + ta, 1.0}, T,
                                   1.0 / std::sqrt(tl * ta));
    canal_b_[i] = Biquad::bilinear({0.0, 0.0, 1.0}, {0.0, c.canal_tau_s_s, 1.0}, T,
                                   1.0 / c.canal_tau_s_s);
    const double K = c.otolith_gain, oa = c.otolith_tau_a_s, ol = c.otolith_tau_l_s,
                 os = c.otolith_tau_s_s;
    otolith_[i] = Biquad::bilinear({0.0, K * oa, K}, {ol * os, ol + os, 1.0}, T,
                                   1.0 / std::sqrt(ol * os));
  }
}

Perception VestibularModel::step(const std::array<double, 3>& f,
                                 const std::array<double, 3>& w) noexcept {
  Perception p;
  const std::array<double, 3> f0{0.0, 0.0, -kGravity_m_s2};
  for (std::size_t i = 0; i < 3; ++i) {
    p.f_m_s2[i] = otolith_[i].step(f[i] - f0[i]);
    p.w_rad_s[i] = canal_b_[i].step(canal_a_[i].step(w[i]));
  }
  return p;
}

void VestibularModel::reset() noexcept {
  for (std::size_t i = 0; i < 3; ++i) {
    canal_a_[i].reset();
    canal_b_[i].reset();
    otolith_[i].reset();
  }
}

}  // namespace wavecue::cueing
