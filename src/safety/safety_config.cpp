// Loads config/safety/*.yaml into SafetyConfig and validates it against the platform's
// mechanical rating, once, at start-up (keys and ranges: docs/safety.md).
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "wavecue/config/node.hpp"
#include "wavecue/kinematics/stewart.hpp"
#include "wavecue/safety/safety_config.hpp"

#ifndef WAVECUE_SOURCE_DIR
#define WAVECUE_SOURCE_DIR "."
#endif

namespace wavecue::safety {
namespace {

using config::Node;

const char* const kLin[3] = {"surge", "sway", "heave"};
const char* const kAng[3] = {"roll", "pitch", "yaw"};

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

// Reads one per-Dof block: linear keys <dof><lin_suffix> in SI, angular <dof><ang_suffix> in
// degrees-based units, each in (min, rating]. Returns SI values.
kinematics::DofArray read_block(const Node& n, const char* lin_suffix, const char* ang_suffix,
                                const kinematics::DofArray& rating, double lin_floor,
                                double ang_floor_deg) {
  kinematics::DofArray out{};
  for (int i = 0; i < 3; ++i) {
    const std::string k = std::string(kLin[i]) + lin_suffix;
    out[i] = n.number(k, lin_floor, rating[i]);
  }
  for (int i = 0; i < 3; ++i) {
    const std::string k = std::string(kAng[i]) + ang_suffix;
    out[3 + i] = deg_to_rad(n.number(k, ang_floor_deg, rad_to_deg(rating[3 + i]) * (1.0 + 1e-12)));
  }
  return out;
}

SafetyConfig build(const Node& root, const kinematics::PlatformConfig& pf) {
  SafetyConfig c;
  c.source = root.file();
  const double T = root.number("cycle_period_s", 1e-4, 0.02);
  c.period_ns = from_seconds(T);
  const double Tn = to_seconds(c.period_ns);

  // Jerk has no mechanical rating in the platform file: range is (0, A/T) (one cycle ramp).
  const Node pose = root.child("pose");
  const auto disp = read_block(pose.child("displacement"), "_m", "_deg", pf.limits.displacement,
                               1e-3, 0.1);
  const auto vel = read_block(pose.child("velocity"), "_m_s", "_deg_s", pf.limits.velocity, 1e-3, 0.1);
  const auto acc = read_block(pose.child("acceleration"), "_m_s2", "_deg_s2",
                              pf.limits.acceleration, 1e-2, 1.0);
  kinematics::DofArray big{};
  for (int i = 0; i < 6; ++i) big[i] = acc[i] / Tn;
  const Node jn = pose.child("jerk");
  const auto jerk = read_block(jn, "_m_s3", "_deg_s3", big, 1e-1, 10.0);
  const double brake_fraction = pose.number("brake_fraction", 0.05, 1.0);
  for (int i = 0; i < 6; ++i) {
    c.axis[i] = AxisLimits{-disp[i], disp[i], vel[i], acc[i], jerk[i], brake_fraction * acc[i]};
    // Consistency (axis_limiter.hpp, invariance): the worst braking excursion must fit in
    // half of the box, else the upper and lower plans could exclude each other.
    const double e = worst_plan_excursion(c.axis[i], Tn);
    if (!(e < disp[i])) {
      const std::string key = i < 3 ? std::string(kLin[i]) + "_m_s3" : std::string(kAng[i - 3]) + "_deg_s3";
      jn.fail(key, "inconsistent: braking from full velocity and acceleration needs " + fmt(e) +
                       (i < 3 ? " m" : " rad") + ", more than half the box (" + fmt(disp[i]) +
                       "); raise the jerk or lower the velocity");
    }
  }
  c.settled = pf.settled_pose;

  const Node legs = root.child("legs");
  const double stroke = pf.leg_max_m - pf.leg_min_m;
  const double margin = legs.number("stroke_margin_m", pf.stroke_margin_m, 0.25 * stroke);
  c.leg_lo_m = pf.leg_min_m + margin;
  c.leg_hi_m = pf.leg_max_m - margin;
  c.leg_speed_max_m_s = legs.number("speed_max_m_s", 1e-3, pf.actuator.max_speed_m_s);
  c.leg_accel_max_m_s2 = legs.number("accel_max_m_s2", 1e-2, pf.actuator.max_accel_m_s2);
  c.check_workspace = legs.boolean_or("check_workspace", true);

  if (auto r = root.child_opt("ramps")) {
    c.ramp_fraction = r->number_or("fraction", c.ramp_fraction, 0.01, 1.0);
    c.ramp_min_s = r->number_or("min_duration_s", c.ramp_min_s, 0.05, 60.0);
  }
  if (auto s = root.child_opt("stop")) {
    c.stop_speed_m_s = s->number_or("speed_m_s", c.stop_speed_m_s, 1e-7, 1e-2);
    c.stop_rate_rad_s = deg_to_rad(s->number_or("rate_deg_s", rad_to_deg(c.stop_rate_rad_s), 1e-5, 1.0));
  }
  const Node w = root.child("watchdogs");
  c.stale_cycles = static_cast<int>(w.integer("stale_cycles", 1, 100000));
  c.overrun_window_cycles = static_cast<int>(w.integer("overrun_window_cycles", 1, 4096));
  c.overrun_max = static_cast<int>(w.integer("overrun_max", 0, c.overrun_window_cycles - 1));
  c.late_factor_percent = static_cast<int>(w.integer_or("late_percent", 150, 101, 1000));
  c.feedback_lost_cycles = static_cast<int>(w.integer("feedback_lost_cycles", 1, 10000));
  c.feedback_delay_cycles = static_cast<int>(w.integer("feedback_delay_cycles", 0, kHistory - 1));
  c.following_error_m = w.number("following_error_m", 1e-5, 0.1);
  c.following_error_cycles = static_cast<int>(w.integer("following_error_cycles", 1, 10000));
  c.fk_every_cycles = static_cast<int>(w.integer("fk_every_cycles", 1, 10000));
  c.fk_tolerance_m = w.number("fk_tolerance_m", 1e-5, 0.1);
  c.fk_tolerance_rad = deg_to_rad(w.number("fk_tolerance_deg", 1e-3, 10.0));
  c.fk_mismatch_checks = static_cast<int>(w.integer("fk_mismatch_checks", 1, 1000));
  c.settled_tolerance_m = w.number("settled_tolerance_m", 1e-5, 0.05);
  root.finish();

  // The settled pose must be a safe place to rest: inside the usable stroke and workspace.
  kinematics::Stewart kin(pf);
  const LegLengths ls = kin.inverse(pf.settled_pose);
  for (double l : ls) {
    if (!(l >= c.leg_lo_m && l <= c.leg_hi_m))
      legs.fail("stroke_margin_m", "the platform's settled pose needs leg length " + fmt(l) +
                                       " m, outside the usable stroke [" + fmt(c.leg_lo_m) + ", " +
                                       fmt(c.leg_hi_m) + "] m; lower the margin");
  }
  const LegLengths lh = kin.inverse(PlatformPose{});
  for (double l : lh) {
    if (!(l >= c.leg_lo_m && l <= c.leg_hi_m))
      legs.fail("stroke_margin_m", "the home pose is outside the usable stroke");
  }
  // The braking plans (all axes at once at B = brake_fraction * A) must be within the legs'
  // acceleration rating everywhere in the box: sampled on a 3^6 grid plus the settled pose,
  // sum_j |dl_i/dq_j| B_j + 20 % for the velocity terms and the poses between grid points.
  double worst = 0;
  for (int g = 0; g <= 729; ++g) {
    std::array<double, 6> q{};
    if (g < 729) {
      int r = g;
      for (int i = 0; i < 6; ++i, r /= 3) q[i] = (r % 3 - 1) * c.axis[i].x_hi;
    } else {
      q = pf.settled_pose.as_array();
    }
    const PlatformPose qp = PlatformPose::from_array(q);
    std::array<double, kLegCount> sum{};
    for (int j = 0; j < 6; ++j) {
      std::array<double, 6> e{};
      e[j] = c.axis[j].b_max;
      const LegLengths d = kin.leg_rates(qp, PlatformPose::from_array(e));
      for (int i = 0; i < kLegCount; ++i) sum[i] += std::fabs(d[i]);
    }
    for (double v : sum) worst = std::max(worst, v);
  }
  if (!(1.2 * worst <= c.leg_accel_max_m_s2))
    pose.fail("brake_fraction", "inconsistent: braking every axis at " + fmt(brake_fraction) +
                                    " of its acceleration limit needs up to " + fmt(1.2 * worst) +
                                    " m/s^2 of leg acceleration, above legs.accel_max_m_s2 = " +
                                    fmt(c.leg_accel_max_m_s2) + "; lower brake_fraction");
  return c;
}

}  // namespace

SafetyConfig load_safety_file(const std::string& path, const kinematics::PlatformConfig& platform) {
  return build(Node::load_file(path), platform);
}

SafetyConfig load_safety_string(const std::string& text, const std::string& name,
                                const kinematics::PlatformConfig& platform) {
  return build(Node::load_string(text, name), platform);
}

std::string default_safety_config_path() {
  namespace fs = std::filesystem;
  if (const char* e = std::getenv("WAVECUE_SAFETY_CONFIG")) return e;
  const std::string a = std::string(WAVECUE_SOURCE_DIR) + "/config/safety/default.yaml";
  if (fs::exists(a)) return a;
  return "config/safety/default.yaml";
}

}  // namespace wavecue::safety
