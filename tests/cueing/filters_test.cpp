// Each discrete section against its continuous transfer function: a sine is run through the
// realised filter and gain and phase are measured and compared with H(jw) at several
// frequencies from 0.01 Hz to 20 Hz.
#include "wavecue/cueing/filters.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "sine_fit.hpp"

using wavecue::cueing::Biquad;
using wavecue::cueing::continuous_response;
using wavecue::cueing::test::measure_response;

namespace {

constexpr double kT = 0.001;
constexpr double kPi = std::numbers::pi;

struct Case {
  std::string name;
  Biquad q;
  std::array<double, 3> num, den;  // continuous TF
  double settle_s;                 // longer than ~6 time constants
};

std::vector<Case> cases() {
  const double wn = 2.5, z = 0.7, wb = 0.4;
  return {
      {"highpass2", Biquad::highpass2(wn, z, kT), {1, 0, 0}, {1, 2 * z * wn, wn * wn}, 8},
      {"lowpass2", Biquad::lowpass2(wn, z, kT), {0, 0, wn * wn}, {1, 2 * z * wn, wn * wn}, 8},
      {"highpass2_over_s2", Biquad::highpass2_over_s2(wn, z, kT), {0, 0, 1},
       {1, 2 * z * wn, wn * wn}, 8},
      {"highpass2_over_s", Biquad::highpass2_over_s(0.3, 1.0, kT), {0, 1, 0}, {1, 0.6, 0.09}, 60},
      {"highpass1", Biquad::highpass1(wb, kT), {0, 1, 0}, {0, 1, wb}, 25},
  };
}

const std::vector<double> kFreqsHz{0.02, 0.1, 0.4, 1.0, 3.0, 10.0, 20.0};

}  // namespace

TEST(Biquad, RealisedResponseMatchesContinuousTransferFunction) {
  for (const auto& c : cases()) {
    for (double fhz : kFreqsHz) {
      const double w = 2 * kPi * fhz;
      if (c.settle_s > 30 && fhz < 0.05) continue;  // would need minutes of samples
      Biquad q = c.q;
      const auto meas = measure_response([&](double x) { return q.step(x); }, w, kT, c.settle_s);
      const auto ref = continuous_response(c.num, c.den, w);
      const double gain_err = std::abs(std::abs(meas) / std::abs(ref) - 1.0);
      const double phase_err = std::abs(std::arg(meas / ref)) * 180 / kPi;
      // Tustin's frequency warping is (wT)^2/12 relative: 0.13 % at 20 Hz.
      EXPECT_LT(gain_err, 0.005) << c.name << " at " << fhz << " Hz";
      EXPECT_LT(phase_err, 0.5) << c.name << " at " << fhz << " Hz";
      // The coefficients' analytic discrete response agrees with the simulation.
      EXPECT_LT(std::abs(c.q.response(w, kT) - meas), 1e-3 * std::abs(ref) + 1e-9) << c.name;
    }
  }
}

TEST(Biquad, PrewarpedCornerIsExactAtItsFrequency) {
  // At w = wn the continuous HP2 has gain 1/(2 zeta) and phase +90 deg; prewarping puts that
  // exactly at wn even at a coarse 100 Hz sample rate, where plain Tustin would not.
  const double wn = 60.0, z = 0.5, T = 0.01;
  const auto q = Biquad::highpass2(wn, z, T);
  const auto h = q.response(wn, T);
  EXPECT_NEAR(std::abs(h), 1.0 / (2 * z), 1e-9);
  EXPECT_NEAR(std::arg(h), kPi / 2, 1e-9);
  const auto plain = Biquad::bilinear({1, 0, 0}, {1, 2 * z * wn, wn * wn}, T, 0.0);
  EXPECT_GT(std::abs(std::abs(plain.response(wn, T)) - 1.0 / (2 * z)), 1e-3);
}

TEST(Biquad, DcGainsAndSettle) {
  auto hp = Biquad::highpass2(2.0, 1.0, kT);
  EXPECT_NEAR(std::abs(hp.response(1e-9, kT)), 0.0, 1e-12);  // zeros at z = 1
  auto lp = Biquad::lowpass2(2.0, 1.0, kT);
  lp.settle(3.0);
  // DC gain = sum(b)/(1 + a1 + a2), both O((wT)^2) = 4e-6: ~1e-11 relative rounding.
  for (int i = 0; i < 100; ++i) EXPECT_NEAR(lp.step(3.0), 3.0, 1e-9);
  auto p = Biquad::highpass2_over_s2(2.0, 1.0, kT);  // DC gain 1/wn^2
  EXPECT_NEAR(p.response(1e-9, kT).real(), 0.25, 1e-9);
}

TEST(Biquad, IdentityAndFirstOrderHasNoPoleAtMinusOne) {
  Biquad id;
  EXPECT_DOUBLE_EQ(id.step(1.25), 1.25);
  const auto c = Biquad::highpass1(0.5, kT).coefficients();
  EXPECT_EQ(c[2], 0.0);  // b2
  EXPECT_EQ(c[4], 0.0);  // a2: first order realised as first order
  EXPECT_GT(c[3], -1.0);
  EXPECT_LT(c[3], 0.0);
}
