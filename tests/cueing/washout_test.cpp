// Classical washout behaviour: zero in/zero out, washout of a sustained step, steady tilt,
// tilt-rate limit, signs, Table 1 on the shipped manoeuvres, the whole channel's frequency
// response against its transfer function, NaN handling, reset, zero allocations.
#include "wavecue/cueing/washout.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "alloc_counter.hpp"
#include "sine_fit.hpp"
#include "wavecue/cueing/config.hpp"
#include "wavecue/cueing/manoeuvres.hpp"

using namespace wavecue;
using namespace wavecue::cueing;

namespace {

constexpr double kG = kGravity_m_s2;
constexpr double kPi = std::numbers::pi;

CueingConfig shipped() { return load_cueing_file("config/cueing/default.yaml"); }

/// Unit gains, limiter far out (linear), tilt off: the channels in isolation.
WashoutConfig linear_config() {
  WashoutConfig c = shipped().washout;
  for (auto& s : c.translational_scale) s = {1.0, 1e3};
  for (auto& s : c.tilt_scale) s = {1.0, 1e3};
  for (auto& s : c.angular_rate) s = {1.0, 1e3};
  c.tilt.rate_max_rad_s = 0.0;
  return c;
}

MotionCue rest() { return MotionCue{}; }

MotionCue surge(double a) {
  MotionCue c;
  c.f_H_H = {a, 0.0, -kG};
  return c;
}

double max_abs_translation(const PlatformPose& p) {
  return std::max({std::fabs(p.x_m), std::fabs(p.y_m), std::fabs(p.z_m)});
}

}  // namespace

TEST(Washout, BoatAtRestGivesNeutralPose) {
  ClassicalWashout wo(shipped());
  for (int i = 0; i < 20000; ++i) {
    const auto p = wo.step(rest());
    ASSERT_EQ(p.x_m, 0.0);
    ASSERT_EQ(p.y_m, 0.0);
    ASSERT_EQ(p.z_m, 0.0);
    ASSERT_EQ(p.roll_rad, 0.0);
    ASSERT_EQ(p.pitch_rad, 0.0);
    ASSERT_EQ(p.yaw_rad, 0.0);
    ASSERT_EQ(wo.status(), kWashoutOk);
  }
  // Platform at neutral reads exactly the resting specific force.
  EXPECT_NEAR(wo.internals().f_P_P[2], -kG, 1e-12);
}

TEST(Washout, SustainedSurgeStepIsWashedOut) {
  const auto cfg = shipped();
  ClassicalWashout wo(cfg);
  double peak = 0;
  for (int i = 0; i < 1000; ++i) wo.step(rest());
  for (int i = 0; i < 60000; ++i) peak = std::max(peak, std::fabs(wo.step(surge(1.5)).x_m));
  const auto p = wo.pose();
  EXPECT_GT(peak, 0.005);                   // it did move (onset cue) ...
  EXPECT_LT(max_abs_translation(p), 1e-3);  // ... and came back to neutral
  for (double a : wo.internals().angle_hp_rad) EXPECT_LT(std::fabs(a), 1e-4);
  EXPECT_GT(p.pitch_rad, 0.0);  // the sustained part is held by the tilt
}

TEST(Washout, SecondOrderHighPassLeavesTheTextbookOffset) {
  // Without the return stage (wb = 0) a step a leaves p = a / wn^2: checks the maths of the
  // translational chain end to end.
  auto c = linear_config();
  for (auto& t : c.translational) t.return_wb_rad_s = 0.0;
  ClassicalWashout wo(c);
  for (int i = 0; i < 30000; ++i) wo.step(surge(0.5));
  const double wn = c.translational[0].hp_wn_rad_s;
  EXPECT_NEAR(wo.pose().x_m, 0.5 / (wn * wn), 1e-6);
}

TEST(Washout, SteadyTiltIsAsinOfScaledSpecificForce) {
  // Unit gain: steady pitch = asin(a/g) within 1 %.
  {
    auto c = shipped().washout;
    c.tilt_scale[0] = {1.0, 1e3};
    ClassicalWashout wo(c);
    const double a = 2.0;
    for (int i = 0; i < 60000; ++i) wo.step(surge(a));
    const double expect = std::asin(a / kG);
    EXPECT_NEAR(wo.internals().tilt_rad[1], expect, 0.01 * expect);
    EXPECT_NEAR(wo.pose().pitch_rad, expect, 0.01 * expect);
  }
  // Shipped tuning: steady pitch = asin(L tanh(k a / L) / g).
  {
    const auto cfg = shipped();
    ClassicalWashout wo(cfg);
    const double a = 1.5;
    for (int i = 0; i < 60000; ++i) wo.step(surge(a));
    const auto& s = cfg.washout.tilt_scale[0];
    const double expect = std::asin(s.limit * std::tanh(s.gain * a / s.limit) / kG);
    EXPECT_NEAR(wo.pose().pitch_rad, expect, 0.01 * expect);
  }
  // Sway: steady roll = -asin(f_y / g) (port side down for a push to starboard).
  {
    auto c = shipped().washout;
    c.tilt_scale[1] = {1.0, 1e3};
    ClassicalWashout wo(c);
    MotionCue m;
    m.f_H_H = {0.0, 1.0, -kG};
    for (int i = 0; i < 60000; ++i) wo.step(m);
    const double expect = -std::asin(1.0 / kG);
    EXPECT_NEAR(wo.pose().roll_rad, expect, 0.01 * std::fabs(expect));
  }
}

TEST(Washout, TiltIsClampedToItsMaximum) {
  auto c = shipped().washout;
  c.tilt_scale[0] = {1.0, 1e3};
  ClassicalWashout wo(c);
  for (int i = 0; i < 60000; ++i) wo.step(surge(9.0));  // asin(0.92) = 66 deg wanted
  EXPECT_NEAR(wo.internals().tilt_rad[1], c.tilt.max_rad, 1e-9);
  EXPECT_TRUE(wo.status() & kTiltSaturated);
}

TEST(Washout, TiltRateAndAccelerationNeverAboveTheirLimits) {
  const auto cfg = shipped();
  const double T = cfg.washout.sample_period_s;
  const double vmax = cfg.washout.tilt.rate_max_rad_s, amax = cfg.washout.tilt.accel_max_rad_s2;
  ClassicalWashout wo(cfg);
  std::array<double, 2> prev_tilt{}, prev_rate{};
  double seen = 0;
  auto check = [&](const MotionCue& m) {
    wo.step(m);
    const auto& in = wo.internals();
    for (std::size_t k = 0; k < 2; ++k) {
      const double rate = (in.tilt_rad[k] - prev_tilt[k]) / T;
      ASSERT_LE(std::fabs(rate), vmax * (1 + 1e-12));
      ASSERT_LE(std::fabs(in.tilt_rate_rad_s[k]), vmax * (1 + 1e-12));
      ASSERT_LE(std::fabs(rate - prev_rate[k]) / T, amax * (1 + 1e-9));
      seen = std::max(seen, std::fabs(rate));
      prev_tilt[k] = in.tilt_rad[k];
      prev_rate[k] = rate;
    }
  };
  // Harsh: square waves of +-6 m/s^2 in x and y with different periods.
  for (int i = 0; i < 40000; ++i) {
    MotionCue m;
    m.f_H_H = {(i / 3000) % 2 ? 6.0 : -6.0, (i / 1700) % 2 ? 6.0 : -6.0, -kG};
    check(m);
  }
  EXPECT_NEAR(seen, vmax, 1e-9);  // the limit was reached, so the test exercised it
  for (const auto& name : manoeuvre_names())
    for (const auto& m : make_manoeuvre(name, T).cues) check(m);
}

TEST(Washout, ForwardAccelerationPitchesTheSeatBack) {
  ClassicalWashout wo(shipped());
  for (int i = 0; i < 5000; ++i) wo.step(surge(2.0));
  const auto& in = wo.internals();
  EXPECT_GT(wo.pose().pitch_rad, 0.0);  // nose up: seat back tilted back
  EXPECT_GT(in.tilt_rad[1], 0.0);
  // The driver is pushed back into the seat: the platform's specific force points forward.
  EXPECT_GT(in.f_P_P[0], 0.3);
  // Onset: the translational channel first accelerates and moves forward (+x). (Later the
  // high-pass brings it back, and the tilt takes over the sustained part.)
  ClassicalWashout wo2(shipped());
  for (int i = 0; i < 100; ++i) wo2.step(surge(2.0));
  EXPECT_GT(wo2.pose().x_m, 0.0);
  EXPECT_GT(wo2.internals().a_hp_F[0], 0.0);
}

TEST(Washout, BrakingPitchesTheSeatForward) {
  ClassicalWashout wo(shipped());
  for (int i = 0; i < 5000; ++i) wo.step(surge(-2.0));
  EXPECT_LT(wo.pose().pitch_rad, 0.0);
  EXPECT_LT(wo.internals().f_P_P[0], -0.3);
}

TEST(Washout, StarboardTurnGivesWhatTheDriverFeels) {
  // In a starboard turn the boat heels into the turn (starboard down, roll > 0) and the driver
  // is thrown outward (to port): specific force f_y > 0 (the seat pushes them to starboard).
  const auto cfg = shipped();
  ClassicalWashout wo(cfg);
  const auto m = make_manoeuvre("turn", cfg.washout.sample_period_s);
  double max_roll_onset = 0, min_tilt = 0;
  double fy_mid_boat = 0, fy_mid_pf = 0;
  for (const auto& c : m.cues) {
    const auto p = wo.step(c);
    const double t = to_seconds(c.t);
    if (t < 2.5) max_roll_onset = std::max(max_roll_onset, p.roll_rad);
    min_tilt = std::min(min_tilt, wo.internals().tilt_rad[0]);
    if (t > 10 && t < 20) {
      fy_mid_boat += c.f_H_H[1];
      fy_mid_pf += wo.internals().f_P_P[1];
    }
  }
  EXPECT_GT(max_roll_onset, 0.02);  // onset: the platform rolls into the turn with the boat
  EXPECT_LT(min_tilt, -0.02);       // sustained: tilt port side down ...
  EXPECT_GT(fy_mid_boat, 0.0);      // ... so that the platform's f_y has the boat's sign
  EXPECT_GT(fy_mid_pf, 0.0);
}

TEST(Washout, UpwardHeaveMovesThePlatformUp) {
  ClassicalWashout wo(shipped());
  MotionCue m;
  m.f_H_H = {0.0, 0.0, -kG - 2.0};  // boat accelerating upward (a_z = -2 m/s^2, NED)
  for (int i = 0; i < 300; ++i) wo.step(m);
  EXPECT_LT(wo.pose().z_m, 0.0);  // z is down-positive: negative = up
  EXPECT_LT(wo.internals().f_P_P[2], -kG);  // the driver feels heavier
}

TEST(Washout, RollRateRollsThePlatformTheSameWay) {
  ClassicalWashout wo(shipped());
  MotionCue m;
  m.w_WH_H = {0.1, -0.1, 0.1};
  for (int i = 0; i < 500; ++i) wo.step(m);
  EXPECT_GT(wo.pose().roll_rad, 0.0);
  EXPECT_LT(wo.pose().pitch_rad, 0.0);
  EXPECT_GT(wo.pose().yaw_rad, 0.0);
  EXPECT_GT(wo.internals().w_FP_P[0], 0.0);
}

TEST(Washout, PitchingAndRollingBoatDemandsNoTranslation) {
  // A boat that only rotates about the head (pitch 4 deg at 0.5 Hz, roll 3 deg at 0.4 Hz, no
  // acceleration) carries gravity components in f_H. The platform renders them by following
  // the attitude, so the translational demand a_F stays small. Subtracting gravity in the
  // boat's axes (the known defect) would demand ~0.45 g sin(4 deg) of surge here.
  const auto cfg = shipped();
  ClassicalWashout wo(cfg);
  const double T = cfg.washout.sample_period_s;
  double max_x = 0, max_y = 0, max_ax = 0;
  for (int i = 0; i < 40000; ++i) {
    const double t = i * T, ramp = std::min(1.0, t / 5.0);
    const double wth = 2 * kPi * 0.5, wph = 2 * kPi * 0.4;
    const double th = ramp * deg_to_rad(4.0) * std::sin(wth * t);
    const double ph = ramp * deg_to_rad(3.0) * std::sin(wph * t);
    const double dth = ramp * deg_to_rad(4.0) * wth * std::cos(wth * t);
    const double dph = ramp * deg_to_rad(3.0) * wph * std::cos(wph * t);
    MotionCue m;  // f_H = R^T (0,0,-g) for R = Ry(th) Rx(ph); w = T^-1 (dph, dth, 0)
    m.f_H_H = {kG * std::sin(th), -kG * std::cos(th) * std::sin(ph),
               -kG * std::cos(th) * std::cos(ph)};
    m.w_WH_H = {dph, std::cos(ph) * dth, -std::sin(ph) * dth};
    const auto p = wo.step(m);
    if (t > 10) {
      max_x = std::max(max_x, std::fabs(p.x_m));
      max_y = std::max(max_y, std::fabs(p.y_m));
      max_ax = std::max(max_ax, std::fabs(wo.internals().a_F[0]));
    }
  }
  EXPECT_LT(max_ax, 0.15 * kG * std::sin(deg_to_rad(4.0)));
  EXPECT_LT(max_x, 0.01);
  EXPECT_LT(max_y, 0.01);
}

TEST(Washout, ShippedManoeuvresStayWithinTable1) {
  const auto cfg = shipped();
  for (const auto& name : manoeuvre_names()) {
    ClassicalWashout wo(cfg);
    double px = 0, pr = 0, pp = 0, py = 0;
    for (const auto& c : make_manoeuvre(name, cfg.washout.sample_period_s).cues) {
      const auto p = wo.step(c);
      EXPECT_FALSE(wo.status() & kPoseBeyondLimits) << name << " t=" << to_seconds(c.t);
      px = std::max(px, max_abs_translation(p));
      pr = std::max(pr, std::fabs(p.roll_rad));
      pp = std::max(pp, std::fabs(p.pitch_rad));
      py = std::max(py, std::fabs(p.yaw_rad));
      if (wo.status() & kPoseBeyondLimits) break;
    }
    EXPECT_LE(px, 0.085) << name;
    EXPECT_LE(pr, deg_to_rad(25.0)) << name;
    EXPECT_LE(pp, deg_to_rad(25.0)) << name;
    EXPECT_LE(py, deg_to_rad(30.0)) << name;
  }
}

TEST(Washout, TranslationalChannelFrequencyResponse) {
  // Whole chain, input f_x to output x (tilt off, gains 1, linear limiter, platform level):
  //   x / f_x = s / ((s^2 + 2 zeta wn s + wn^2)(s + wb))
  const auto c = linear_config();
  const double T = c.sample_period_s;
  const auto& t = c.translational[0];
  for (double fhz : {0.05, 0.2, 0.5, 1.0, 3.0, 10.0}) {
    const double w = 2 * kPi * fhz;
    ClassicalWashout wo(c);
    const double amp = 0.01;
    const auto meas = wavecue::cueing::test::measure_response(
        [&](double x) { return wo.step(surge(amp * x)).x_m / amp; }, w, T, 40.0);
    const std::complex<double> s(0, w);
    const auto ref = s / ((s * s + 2 * t.hp_zeta * t.hp_wn_rad_s * s + t.hp_wn_rad_s * t.hp_wn_rad_s) *
                          (s + t.return_wb_rad_s));
    EXPECT_NEAR(std::abs(meas) / std::abs(ref), 1.0, 0.005) << fhz << " Hz";
    EXPECT_NEAR(std::arg(meas / ref) * 180 / kPi, 0.0, 0.5) << fhz << " Hz";
    // a_hp is the same chain times s^2
    ClassicalWashout wo2(c);
    const auto meas_a = wavecue::cueing::test::measure_response(
        [&](double x) {
          wo2.step(surge(amp * x));
          return wo2.internals().a_hp_F[0] / amp;
        },
        w, T, 40.0);
    EXPECT_NEAR(std::abs(meas_a) / std::abs(ref * s * s), 1.0, 0.005) << fhz << " Hz";
  }
}

TEST(Washout, RotationalChannelFrequencyResponse) {
  // Pitch rate q to pitch angle (level platform, small amplitude): s / (s^2 + 2 zeta wn s + wn^2)
  const auto c = linear_config();
  const double T = c.sample_period_s;
  const auto& r = c.rotational[1];
  for (double fhz : {0.1, 0.3, 1.0, 3.0}) {
    const double w = 2 * kPi * fhz;
    ClassicalWashout wo(c);
    const double amp = 1e-4;
    const auto meas = wavecue::cueing::test::measure_response(
        [&](double x) {
          MotionCue m;
          m.w_WH_H = {0.0, amp * x, 0.0};
          return wo.step(m).pitch_rad / amp;
        },
        w, T, 60.0);
    const std::complex<double> s(0, w);
    const auto ref = s / (s * s + 2 * r.hp_zeta * r.hp_wn_rad_s * s + r.hp_wn_rad_s * r.hp_wn_rad_s);
    EXPECT_NEAR(std::abs(meas) / std::abs(ref), 1.0, 0.005) << fhz << " Hz";
    EXPECT_NEAR(std::arg(meas / ref) * 180 / kPi, 0.0, 0.5) << fhz << " Hz";
  }
}

TEST(Washout, TiltLowPassFrequencyResponse) {
  // f_x to the tilt target, small amplitude (asin linear), rate limit far out:
  //   sin(tilt_target) g / f_x = wn^2 / (s^2 + 2 zeta wn s + wn^2)
  auto c = linear_config();
  c.tilt.rate_max_rad_s = 1e3;
  c.tilt.accel_max_rad_s2 = 1e6;
  const double T = c.sample_period_s;
  for (double fhz : {0.05, 0.3, 1.0, 3.0}) {
    const double w = 2 * kPi * fhz;
    ClassicalWashout wo(c);
    const double amp = 1e-3;
    const auto meas = wavecue::cueing::test::measure_response(
        [&](double x) {
          wo.step(surge(amp * x));
          return std::sin(wo.internals().tilt_target_rad[1]) * kG / amp;
        },
        w, T, 10.0);
    const std::complex<double> s(0, w);
    const double wn = c.tilt.lp_wn_rad_s, z = c.tilt.lp_zeta;
    const auto ref = wn * wn / (s * s + 2 * z * wn * s + wn * wn);
    EXPECT_NEAR(std::abs(meas) / std::abs(ref), 1.0, 0.01) << fhz << " Hz";
    EXPECT_NEAR(std::arg(meas / ref) * 180 / kPi, 0.0, 1.0) << fhz << " Hz";
  }
}

TEST(Washout, SoftLimiterIsSmoothAndBounded) {
  auto c = linear_config();
  c.translational_scale[0] = {0.5, 2.0};
  c.tilt_scale[0] = {0.5, 2.0};
  ClassicalWashout wo(c);
  wo.step(surge(1e6));
  EXPECT_LT(wo.internals().a_s_F[0], 2.0 + 1e-12);
  EXPECT_NEAR(wo.internals().a_s_F[0], 2.0, 1e-9);
  EXPECT_NEAR(wo.internals().f_t_H[0], 2.0, 1e-9);
  wo.reset();
  wo.step(surge(0.01));
  EXPECT_DOUBLE_EQ(wo.internals().a_s_F[0], 2.0 * std::tanh(0.5 * 0.01 / 2.0));
  EXPECT_NEAR(wo.internals().a_s_F[0], 0.005, 2e-8);  // slope k near zero
  EXPECT_NEAR(wo.internals().f_t_H[0], 0.005, 2e-8);
}

TEST(Washout, NanInputIsRejectedAndNeverReachesTheOutput) {
  const auto cfg = shipped();
  ClassicalWashout wo(cfg), ref(cfg);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int i = 0; i < 1000; ++i) {
    wo.step(surge(1.0));
    ref.step(surge(1.0));
  }
  MotionCue bad = surge(1.0);
  bad.f_H_H[2] = nan;
  bad.w_WH_H[0] = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 100; ++i) {
    const auto p = wo.step(bad);
    EXPECT_TRUE(wo.status() & kInputRejected);
    for (double v : p.as_array()) ASSERT_TRUE(std::isfinite(v));
    // The bad components were held at their last good values: same as the clean run.
    const auto q = ref.step(surge(1.0));
    EXPECT_NEAR(p.x_m, q.x_m, 1e-12);
    EXPECT_NEAR(p.pitch_rad, q.pitch_rad, 1e-12);
  }
  EXPECT_EQ(wo.counters().rejected_inputs, 100u);
  wo.step(surge(1.0));
  EXPECT_FALSE(wo.status() & kInputRejected);  // recovers on the next good sample
  // NaN from the very first sample: held at rest, pose stays neutral.
  ClassicalWashout fresh(cfg);
  MotionCue all_nan;
  all_nan.f_H_H = {nan, nan, nan};
  all_nan.w_WH_H = {nan, nan, nan};
  for (int i = 0; i < 100; ++i) EXPECT_EQ(fresh.step(all_nan).pitch_rad, 0.0);
}

TEST(Washout, ResetReturnsToNeutralAndIsRepeatable) {
  const auto cfg = shipped();
  ClassicalWashout wo(cfg);
  const auto m = make_manoeuvre("waves", cfg.washout.sample_period_s);
  PlatformPose first{};
  for (std::size_t i = 0; i < 5000; ++i) first = wo.step(m.cues[i]);
  wo.reset();
  EXPECT_EQ(wo.pose().pitch_rad, 0.0);
  EXPECT_EQ(wo.step(rest()).as_array(), PlatformPose{}.as_array());
  wo.reset();
  PlatformPose again{};
  for (std::size_t i = 0; i < 5000; ++i) again = wo.step(m.cues[i]);
  EXPECT_EQ(first.as_array(), again.as_array());  // deterministic from neutral
}

TEST(Washout, StepAllocatesNothing) {
  const auto cfg = shipped();
  const auto m = make_manoeuvre("turn", cfg.washout.sample_period_s);
  ClassicalWashout wo(cfg);
  MotionCue bad;
  bad.f_H_H[0] = std::numeric_limits<double>::quiet_NaN();
  wavecue::test::AllocationCounter counter;
  for (const auto& c : m.cues) wo.step(c);
  wo.step(bad);
  wo.reset();
  wo.step(rest());
  EXPECT_EQ(counter.allocations(), 0u);
}

TEST(Washout, UnusableConfigIsRefusedAtConstruction) {
  auto c = shipped().washout;
  c.translational_scale[1].limit = 0.0;  // would divide by zero in the limiter
  EXPECT_THROW(ClassicalWashout{c}, std::invalid_argument);
  c = shipped().washout;
  c.rotational[0].hp_wn_rad_s = 5000.0;  // beyond Nyquist at 1 kHz
  EXPECT_THROW(ClassicalWashout{c}, std::invalid_argument);
  c = shipped().washout;
  c.sample_period_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(ClassicalWashout{c}, std::invalid_argument);
}

TEST(Washout, StepIsNoexcept) {
  ClassicalWashout wo(shipped());
  static_assert(noexcept(wo.step(MotionCue{})));
  static_assert(noexcept(wo.reset()));
  SUCCEED();
}
