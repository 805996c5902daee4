#include "wavecue/cueing/washout.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace wavecue::cueing {

namespace {

constexpr double kG = kGravity_m_s2;

inline double soft_limit(const ScaleLimit& s, double u) noexcept {
  return s.limit * std::tanh(s.gain * u / s.limit);
}

inline double clamp(double v, double lo, double hi) noexcept { return std::min(std::max(v, lo), hi); }

// R_FP for ZYX Euler angles (roll phi, pitch theta, yaw psi): R = Rz(psi) Ry(theta) Rx(phi).
inline void set_attitude(double phi, double theta, double psi, std::array<double, 9>& R,
                         double& sf, double& cf, double& st, double& ct) noexcept {
  cf = std::cos(phi);
  sf = std::sin(phi);
  ct = std::cos(theta);
  st = std::sin(theta);
  const double cp = std::cos(psi), sp = std::sin(psi);
  R = {cp * ct, cp * st * sf - sp * cf, cp * st * cf + sp * sf,
       sp * ct, sp * st * sf + cp * cf, sp * st * cf - cp * sf,
       -st,     ct * sf,                ct * cf};
}

// Start-up check of a config that may not come from the loader (tests, other subsystems):
// everything the filters divide by or prewarp with must be usable.
void validate(const WashoutConfig& c) {
  auto need = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("ClassicalWashout: ") + what);
  };
  const double T = c.sample_period_s;
  need(std::isfinite(T) && T > 0, "sample_period_s must be > 0");
  const double w_max = 3.14159265358979 / T / 2;  // prewarp needs w T / 2 < pi / 2
  auto scale_ok = [](const ScaleLimit& s) {
    return std::isfinite(s.gain) && std::isfinite(s.limit) && s.limit > 0;
  };
  for (const auto& s : c.translational_scale) need(scale_ok(s), "translational scale limit must be > 0");
  for (const auto& s : c.tilt_scale) need(scale_ok(s), "tilt scale limit must be > 0");
  for (const auto& s : c.angular_rate) need(scale_ok(s), "angular-rate scale limit must be > 0");
  for (const auto& t : c.translational) {
    need(t.hp_wn_rad_s > 0 && t.hp_wn_rad_s < w_max, "translational hp_wn out of (0, Nyquist/2)");
    need(t.hp_zeta > 0 && std::isfinite(t.hp_zeta), "translational hp_zeta must be > 0");
    need(t.return_wb_rad_s >= 0 && t.return_wb_rad_s < w_max, "return_wb out of [0, Nyquist/2)");
  }
  for (const auto& r : c.rotational) {
    need(r.hp_wn_rad_s > 0 && r.hp_wn_rad_s < w_max, "rotational hp_wn out of (0, Nyquist/2)");
    need(r.hp_zeta > 0 && std::isfinite(r.hp_zeta), "rotational hp_zeta must be > 0");
  }
  need(c.tilt.lp_wn_rad_s > 0 && c.tilt.lp_wn_rad_s < w_max, "tilt lp_wn out of (0, Nyquist/2)");
  need(c.tilt.lp_zeta > 0 && std::isfinite(c.tilt.lp_zeta), "tilt lp_zeta must be > 0");
  need(c.tilt.max_rad >= 0 && c.tilt.max_rad < 1.5, "tilt max must be in [0, 1.5) rad");
  need(c.tilt.rate_max_rad_s >= 0 && std::isfinite(c.tilt.rate_max_rad_s), "tilt rate >= 0");
  need(c.tilt.accel_max_rad_s2 > 0 && std::isfinite(c.tilt.accel_max_rad_s2), "tilt accel > 0");
}

bool all_finite(const std::array<double, 3>& v) noexcept {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

}  // namespace

ClassicalWashout::ClassicalWashout(const CueingConfig& cfg) : ClassicalWashout(cfg.washout) {}

ClassicalWashout::ClassicalWashout(const WashoutConfig& cfg) : cfg_(cfg) {
  validate(cfg_);
  const double T = cfg_.sample_period_s;
  for (std::size_t i = 0; i < 3; ++i) {
    const auto& t = cfg_.translational[i];
    t_hp_[i] = Biquad::highpass2(t.hp_wn_rad_s, t.hp_zeta, T);
    t_hp_ret_[i] = Biquad::highpass1(t.return_wb_rad_s, T);
    t_pos_[i] = Biquad::highpass2_over_s2(t.hp_wn_rad_s, t.hp_zeta, T);
    t_pos_ret_[i] = Biquad::highpass1(t.return_wb_rad_s, T);
    const auto& r = cfg_.rotational[i];
    r_hp_[i] = Biquad::highpass2(r.hp_wn_rad_s, r.hp_zeta, T);
    r_ang_[i] = Biquad::highpass2_over_s(r.hp_wn_rad_s, r.hp_zeta, T);
  }
  for (auto& f : tilt_lp_) f = Biquad::lowpass2(cfg_.tilt.lp_wn_rad_s, cfg_.tilt.lp_zeta, T);
  sin_tilt_max_ = std::sin(cfg_.tilt.max_rad);
  reset();
}

void ClassicalWashout::reset() noexcept {
  for (std::size_t i = 0; i < 3; ++i) {
    t_hp_[i].reset();
    t_hp_ret_[i].reset();
    t_pos_[i].reset();
    t_pos_ret_[i].reset();
    r_hp_[i].reset();
    r_ang_[i].reset();
  }
  for (auto& f : tilt_lp_) f.reset();
  tilt_ = {};
  tilt_rate_ = {};
  last_f_ = {0.0, 0.0, -kG};
  last_w_ = {};
  pose_ = {};
  prev_pose_ = {};
  att_ = Attitude{};
  in_ = WashoutInternals{};
  in_.f_P_P = {0.0, 0.0, -kG};
  status_ = kWashoutOk;
}

PlatformPose ClassicalWashout::step(const MotionCue& cue) noexcept {
  const double T = cfg_.sample_period_s;
  std::uint32_t st = kWashoutOk;
  ++counters_.steps;

  // ---- input validation: hold the last finite value of a bad component ----
  bool bad = false;
  for (std::size_t i = 0; i < 3; ++i) {
    if (std::isfinite(cue.f_H_H[i])) last_f_[i] = cue.f_H_H[i]; else bad = true;
    if (std::isfinite(cue.w_WH_H[i])) last_w_[i] = cue.w_WH_H[i]; else bad = true;
  }
  if (bad) {
    st |= kInputRejected;
    ++counters_.rejected_inputs;
  }

  // ---- translational: into F with the platform's attitude, add gravity there, scale ----
  const auto& R = att_.R;  // R_FP of the previous pose
  const auto& f = last_f_;
  std::array<double, 3> a{}, as{};
  for (std::size_t i = 0; i < 3; ++i)
    a[i] = R[3 * i] * f[0] + R[3 * i + 1] * f[1] + R[3 * i + 2] * f[2];
  a[2] += kG;
  std::array<double, 3> p{};
  for (std::size_t i = 0; i < 3; ++i) {
    as[i] = soft_limit(cfg_.translational_scale[i], a[i]);
    in_.a_hp_F[i] = t_hp_ret_[i].step(t_hp_[i].step(as[i]));
    p[i] = t_pos_ret_[i].step(t_pos_[i].step(as[i]));
  }
  in_.a_F = a;
  in_.a_s_F = as;
  in_.p_hp_F = p;

  std::array<double, 3> ws{};
  for (std::size_t i = 0; i < 3; ++i) ws[i] = soft_limit(cfg_.angular_rate[i], last_w_[i]);
  in_.w_s_H = ws;

  // ---- tilt coordination ----
  const double smax = sin_tilt_max_;
  const double amax = cfg_.tilt.accel_max_rad_s2, vmax = cfg_.tilt.rate_max_rad_s;
  // index 0 = roll (from f_y), 1 = pitch (from f_x)
  in_.f_t_H = {soft_limit(cfg_.tilt_scale[0], f[0]), soft_limit(cfg_.tilt_scale[1], f[1])};
  const double flp_x = tilt_lp_[0].step(in_.f_t_H[0]);
  const double flp_y = tilt_lp_[1].step(in_.f_t_H[1]);
  in_.f_lp_H = {flp_x, flp_y};
  const double arg[2] = {-flp_y / kG, flp_x / kG};
  for (std::size_t k = 0; k < 2; ++k) {
    double s = arg[k];
    if (s > smax || s < -smax) {
      st |= kTiltSaturated;
      s = clamp(s, -smax, smax);
    }
    const double target = std::asin(s);
    in_.tilt_target_rad[k] = target;
    const double e = target - tilt_[k];
    const double ae = std::fabs(e);
    double mag = std::min({vmax, std::sqrt(2.0 * amax * ae), ae / T});
    const double want = e >= 0.0 ? mag : -mag;
    const double dv = clamp(want - tilt_rate_[k], -amax * T, amax * T);
    if (dv != want - tilt_rate_[k] || mag == vmax) st |= kTiltRateLimited;
    tilt_rate_[k] = clamp(tilt_rate_[k] + dv, -vmax, vmax);
    tilt_[k] += tilt_rate_[k] * T;
  }
  in_.tilt_rad = tilt_;
  in_.tilt_rate_rad_s = tilt_rate_;

  // ---- rotational: body rates -> Euler rates, high-pass, integrate ----
  const double sf = att_.sf, cf = att_.cf;
  const double ct = std::max(att_.ct, 0.1);  // |theta| stays far below 84 deg
  const double tt = att_.st / ct;
  const std::array<double, 3> er{ws[0] + sf * tt * ws[1] + cf * tt * ws[2], cf * ws[1] - sf * ws[2],
                                 (sf * ws[1] + cf * ws[2]) / ct};
  in_.euler_rate_rad_s = er;
  for (std::size_t i = 0; i < 3; ++i) {
    in_.euler_rate_hp_rad_s[i] = r_hp_[i].step(er[i]);
    in_.angle_hp_rad[i] = r_ang_[i].step(er[i]);
  }

  PlatformPose out{p[0], p[1], p[2], in_.angle_hp_rad[0] + tilt_[0], in_.angle_hp_rad[1] + tilt_[1],
                   in_.angle_hp_rad[2]};

  // ---- state sanity: never hand out NaN ----
  bool ok = std::isfinite(out.x_m) && std::isfinite(out.y_m) && std::isfinite(out.z_m) &&
            std::isfinite(out.roll_rad) && std::isfinite(out.pitch_rad) &&
            std::isfinite(out.yaw_rad) && all_finite(in_.a_hp_F);
  if (!ok) {
    const auto counters = counters_;
    reset();
    counters_ = counters;
    ++counters_.state_resets;
    status_ = st | kStateReset;
    return pose_;
  }

  // ---- diagnostics: the platform's commanded specific force and angular rate in P ----
  // The new pose's attitude: used here and, next step, as R_FP(beta_P).
  Attitude nx;
  set_attitude(out.roll_rad, out.pitch_rad, out.yaw_rad, nx.R, nx.sf, nx.cf, nx.st, nx.ct);
  const auto& Rp = nx.R;
  const std::array<double, 3> ag{in_.a_hp_F[0], in_.a_hp_F[1], in_.a_hp_F[2] - kG};
  for (std::size_t i = 0; i < 3; ++i)
    in_.f_P_P[i] = Rp[i] * ag[0] + Rp[3 + i] * ag[1] + Rp[6 + i] * ag[2];
  const double dphi = (out.roll_rad - prev_pose_.roll_rad) / T;
  const double dth = (out.pitch_rad - prev_pose_.pitch_rad) / T;
  const double dpsi = (out.yaw_rad - prev_pose_.yaw_rad) / T;
  const double sfo = nx.sf, cfo = nx.cf, sto = nx.st, cto = nx.ct;
  in_.w_FP_P = {dphi - sto * dpsi, cfo * dth + sfo * cto * dpsi, -sfo * dth + cfo * cto * dpsi};

  const auto& L = cfg_.limits;
  if (std::fabs(out.x_m) > L.translation_m || std::fabs(out.y_m) > L.translation_m ||
      std::fabs(out.z_m) > L.translation_m || std::fabs(out.roll_rad) > L.roll_rad ||
      std::fabs(out.pitch_rad) > L.pitch_rad || std::fabs(out.yaw_rad) > L.yaw_rad)
    st |= kPoseBeyondLimits;

  prev_pose_ = out;
  att_ = nx;
  pose_ = out;
  status_ = st;
  return out;
}

}  // namespace wavecue::cueing
