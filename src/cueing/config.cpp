#include "wavecue/cueing/config.hpp"

#include "wavecue/core/conventions.hpp"

namespace wavecue::cueing {

namespace {

std::array<double, 3> deg3(std::array<double, 3> v) {
  for (auto& x : v) x = deg_to_rad(x);
  return v;
}

WashoutConfig parse_washout(const config::Node& w) {
  WashoutConfig c;
  c.sample_period_s = w.number("sample_period_s", 1e-4, 0.01);

  const auto scale = w.child("scale");
  const auto st = scale.child("translational");
  const auto st_gain = st.vec<3>("gain", 0.0, 2.0);
  const auto st_lim = st.vec<3>("limit_m_s2", 0.01, 50.0);
  const auto sl = scale.child("tilt");
  const auto sl_gain = sl.vec<2>("gain", 0.0, 2.0);
  const auto sl_lim = sl.vec<2>("limit_m_s2", 0.01, 50.0);
  const auto ar = scale.child("angular_rate");
  const auto ar_gain = ar.vec<3>("gain", 0.0, 2.0);
  const auto ar_lim = deg3(ar.vec<3>("limit_deg_s", 0.1, 500.0));
  for (std::size_t i = 0; i < 3; ++i) {
    c.translational_scale[i] = {st_gain[i], st_lim[i]};
    c.angular_rate[i] = {ar_gain[i], ar_lim[i]};
  }
  for (std::size_t i = 0; i < 2; ++i) c.tilt_scale[i] = {sl_gain[i], sl_lim[i]};

  const auto tr = w.child("translational");
  const auto t_wn = tr.vec<3>("hp_wn_rad_s", 0.05, 50.0);
  const auto t_z = tr.vec<3>("hp_zeta", 0.1, 3.0);
  const auto t_wb = tr.vec<3>("return_wb_rad_s", 0.0, 20.0);
  const auto ro = w.child("rotational");
  const auto r_wn = ro.vec<3>("hp_wn_rad_s", 0.01, 50.0);
  const auto r_z = ro.vec<3>("hp_zeta", 0.1, 3.0);
  for (std::size_t i = 0; i < 3; ++i) {
    c.translational[i] = {t_wn[i], t_z[i], t_wb[i]};
    c.rotational[i] = {r_wn[i], r_z[i]};
  }

  const auto ti = w.child("tilt");
  c.tilt.lp_wn_rad_s = ti.number("lp_wn_rad_s", 0.05, 50.0);
  c.tilt.lp_zeta = ti.number("lp_zeta", 0.1, 3.0);
  c.tilt.max_rad = deg_to_rad(ti.number("max_deg", 0.0, 30.0));
  c.tilt.rate_max_rad_s = deg_to_rad(ti.number("rate_max_deg_s", 0.0, 30.0));
  c.tilt.accel_max_rad_s2 = deg_to_rad(ti.number("accel_max_deg_s2", 0.1, 500.0));

  const auto li = w.child("limits");
  c.limits.translation_m = li.number("translation_m", 0.001, 1.0);
  c.limits.roll_rad = deg_to_rad(li.number("roll_deg", 0.1, 45.0));
  c.limits.pitch_rad = deg_to_rad(li.number("pitch_deg", 0.1, 45.0));
  c.limits.yaw_rad = deg_to_rad(li.number("yaw_deg", 0.1, 90.0));

  // Cross-field checks: a tilt beyond the platform's own limit can never be rendered.
  if (c.tilt.max_rad > c.limits.roll_rad || c.tilt.max_rad > c.limits.pitch_rad)
    ti.fail("max_deg", "tilt limit must not exceed limits.roll_deg / limits.pitch_deg");
  // Prewarping needs w T / 2 < pi / 2 with room to spare: keep every corner below Nyquist / 4.
  const double w_nyq = 3.14159265358979 / c.sample_period_s;
  for (std::size_t i = 0; i < 3; ++i) {
    if (t_wn[i] > w_nyq / 4 || t_wb[i] > w_nyq / 4) tr.fail("hp_wn_rad_s", "corner above Nyquist/4");
    if (r_wn[i] > w_nyq / 4) ro.fail("hp_wn_rad_s", "corner above Nyquist/4");
  }
  return c;
}

VestibularConfig parse_vestibular(const config::Node& v) {
  VestibularConfig c;
  c.canal_tau_l_s = v.vec<3>("canal_tau_l_s", 0.1, 100.0);
  c.canal_tau_s_s = v.number("canal_tau_s_s", 0.001, 10.0);
  c.canal_tau_a_s = v.number("canal_tau_a_s", 0.1, 1000.0);
  c.otolith_gain = v.number("otolith_gain", 0.01, 10.0);
  c.otolith_tau_a_s = v.number("otolith_tau_a_s", 0.01, 100.0);
  c.otolith_tau_l_s = v.number("otolith_tau_l_s", 0.01, 100.0);
  c.otolith_tau_s_s = v.number("otolith_tau_s_s", 0.001, 10.0);
  return c;
}

EvaluationConfig parse_evaluation(const config::Node& e) {
  EvaluationConfig c;
  c.specific_force_threshold_m_s2 = e.vec<3>("specific_force_threshold_m_s2", 0.0, 10.0);
  c.angular_rate_threshold_rad_s = deg3(e.vec<3>("angular_rate_threshold_deg_s", 0.0, 100.0));
  return c;
}

}  // namespace

CueingConfig parse_cueing(const config::Node& root) {
  CueingConfig c;
  c.washout = parse_washout(root.child("washout"));
  if (auto v = root.child_opt("vestibular")) c.vestibular = parse_vestibular(*v);
  if (auto e = root.child_opt("evaluation")) c.evaluation = parse_evaluation(*e);
  return c;
}

CueingConfig load_cueing_file(const std::string& path) {
  const auto root = config::Node::load_file(path);
  auto c = parse_cueing(root);
  root.finish();
  return c;
}

}  // namespace wavecue::cueing
