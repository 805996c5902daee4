// Vestibular model and evaluation.
#include "wavecue/cueing/evaluate.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "alloc_counter.hpp"
#include "sine_fit.hpp"
#include "wavecue/cueing/manoeuvres.hpp"
#include "wavecue/cueing/vestibular.hpp"

using namespace wavecue;
using namespace wavecue::cueing;

namespace {
constexpr double kT = 0.001;
constexpr double kPi = std::numbers::pi;
CueingConfig shipped() { return load_cueing_file("config/cueing/default.yaml"); }
}  // namespace

TEST(Vestibular, CanalResponseMatchesTransferFunction) {
  const VestibularConfig c;
  for (double fhz : {0.05, 0.2, 1.0, 3.0}) {
    VestibularModel v(c, kT);
    const double w = 2 * kPi * fhz;
    const auto meas = wavecue::cueing::test::measure_response(
        [&](double x) { return v.step({0, 0, -kGravity_m_s2}, {x, 0, 0}).w_rad_s[0]; }, w, kT,
        fhz < 0.1 ? 200.0 : 120.0);
    const std::complex<double> s(0, w);
    const double tl = c.canal_tau_l_s[0], ta = c.canal_tau_a_s, ts = c.canal_tau_s_s;
    const auto ref = tl * ta * s * s / ((tl * s + 1.0) * (ts * s + 1.0) * (ta * s + 1.0));
    EXPECT_NEAR(std::abs(meas) / std::abs(ref), 1.0, 0.01) << fhz;
    EXPECT_NEAR(std::arg(meas / ref) * 180 / kPi, 0.0, 1.0) << fhz;
  }
}

TEST(Vestibular, OtolithDcGainAndSustainedRateFades) {
  const VestibularConfig c;
  VestibularModel v(c, kT);
  Perception p;
  for (int i = 0; i < 200000; ++i) p = v.step({1.0, 0.0, -kGravity_m_s2}, {0.1, 0, 0});
  EXPECT_NEAR(p.f_m_s2[0], c.otolith_gain, 1e-3);  // DC gain K
  EXPECT_NEAR(p.f_m_s2[2], 0.0, 1e-12);            // resting 1 g is no cue
  EXPECT_LT(std::fabs(p.w_rad_s[0]), 0.01);         // a sustained rate is no longer felt
}

TEST(Evaluation, RestHasNoErrorAndNoFalseCues) {
  const auto cfg = shipped();
  const auto m = make_manoeuvre("rest");
  const auto ev = evaluate(cfg, "rest", m.cues);
  for (const auto& a : ev.specific_force) {
    EXPECT_EQ(a.rms_error, 0.0);
    EXPECT_EQ(a.false_cues, 0);
    EXPECT_TRUE(std::isnan(a.correlation));
  }
  for (double v : ev.peak_abs) EXPECT_EQ(v, 0.0);
}

TEST(Evaluation, FalseCueDetectorFiresOnAReversedCue) {
  // A washout whose pitch rotational channel is made wrong-way (negative gain is refused by the
  // loader, so flip it here) must show false cues, the default must not.
  auto cfg = shipped();
  const auto m = make_manoeuvre("waves");
  const auto good = evaluate(cfg, "waves", m.cues);
  EXPECT_EQ(good.angular_rate[1].false_cues, 0);
  EXPECT_GT(good.angular_rate[1].correlation, 0.9);
  cfg.washout.angular_rate[1].gain = -1.0;
  const auto bad = evaluate(cfg, "waves", m.cues);
  EXPECT_GT(bad.angular_rate[1].false_cues, 5);
  EXPECT_LT(bad.angular_rate[1].correlation, -0.5);
}

TEST(Evaluation, DefaultTuningRendersTheMainCues) {
  // Regression guard on the shipped tuning for the speed-boat's main cues (pitch, roll,
  // heave) and the surge onset; the figures are in docs/cueing.md.
  const auto cfg = shipped();
  const auto waves = evaluate(cfg, "waves", make_manoeuvre("waves").cues);
  EXPECT_GT(waves.angular_rate[0].correlation, 0.95);   // roll
  EXPECT_GT(waves.angular_rate[1].correlation, 0.95);   // pitch
  EXPECT_GT(waves.specific_force[2].correlation, 0.7);  // heave
  const auto acc = evaluate(cfg, "acceleration", make_manoeuvre("acceleration").cues);
  EXPECT_GT(acc.specific_force[0].correlation, 0.8);
  EXPECT_GT(acc.angular_rate[1].correlation, 0.85);
  EXPECT_EQ(acc.specific_force[0].false_cues, 0);
  EXPECT_LE(acc.max_tilt_rate_rad_s, cfg.washout.tilt.rate_max_rad_s + 1e-12);
}

TEST(Vestibular, StepAllocatesNothing) {
  VestibularModel v(VestibularConfig{}, kT);
  wavecue::test::AllocationCounter counter;
  for (int i = 0; i < 1000; ++i) v.step({0.1, 0, -9.8}, {0.1, 0, 0});
  EXPECT_EQ(counter.allocations(), 0u);
}

TEST(Manoeuvres, UnknownNameThrowsAndRestIsRest) {
  EXPECT_THROW(make_manoeuvre("loop"), std::invalid_argument);
  for (const auto& c : make_manoeuvre("rest").cues) {
    EXPECT_EQ(c.f_H_H[2], -kGravity_m_s2);
    EXPECT_EQ(c.w_WH_H[0], 0.0);
  }
}

TEST(Manoeuvres, TurnIsConsistent) {
  // Steady part of the turn: yaw rate r = V/R in the world, heel 8 deg: body rates and the
  // lateral specific force follow from the kinematics.
  const auto m = make_manoeuvre("turn");
  const auto& c = m.cues[10000];  // t = 10 s, steady turn
  const double V = 15 * kKnot_m_s, r = V / 25.0, phi = 8 * kPi / 180, th = 2 * kPi / 180;
  EXPECT_NEAR(c.w_WH_H[2], std::cos(phi) * std::cos(th) * r, 1e-6);
  EXPECT_NEAR(c.w_WH_H[1], std::sin(phi) * std::cos(th) * r, 1e-6);
  const double fy = V * r * std::cos(phi) - kGravity_m_s2 * std::sin(phi) * std::cos(th);
  EXPECT_NEAR(c.f_H_H[1], fy, 1e-4);
  EXPECT_GT(c.f_H_H[1], 0.0);  // outward push remains (the boat heels less than coordinated)
}
