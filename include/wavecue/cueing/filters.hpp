#pragma once
// Discrete second-order sections for the washout and the vestibular model.
//
// A continuous section   H(s) = (n2 s^2 + n1 s + n0) / (d2 s^2 + d1 s + d0)
// is discretised by the bilinear (Tustin) transform with prewarping:
//     s <- K (z - 1) / (z + 1),   K = w_p / tan(w_p T / 2)   (K = 2/T when w_p = 0),
// which maps the continuous frequency w_p exactly onto the discrete one and keeps stability
// (left half-plane -> inside the unit circle). Multiplying through by (z + 1)^2:
//     B(z) = n2 K^2 (1 - 2z^-1 + z^-2) + n1 K (1 - z^-2) + n0 (1 + 2z^-1 + z^-2),  same for A,
// then normalised by A's leading coefficient. A first-order section (n2 = d2 = 0) is mapped
// with (z + 1) only, so no pole/zero pair is left cancelling at z = -1.
//
// Realisation: transposed direct form II,
//     y = b0 x + z1;  z1 = b1 x - a1 y + z2;  z2 = b2 x - a2 y.
// In double precision this is accurate for the corner frequencies used here (0.03-30 rad/s at
// T = 1 ms; pole radius 1 - O(wT), far from rounding trouble).
// Hand-written (instead of a DSP library) because it is ten lines, allocation-free, noexcept,
// and the exact discretisation has to be documented and tested anyway.

#include <array>
#include <complex>

namespace wavecue::cueing {

class Biquad {
 public:
  Biquad() = default;  // identity: y = x

  /// Bilinear transform of (n2 s^2 + n1 s + n0)/(d2 s^2 + d1 s + d0) at sample period T (s),
  /// prewarped at w_p (rad/s, 0 = plain Tustin). num = {n2, n1, n0}, den = {d2, d1, d0}.
  static Biquad bilinear(const std::array<double, 3>& num, const std::array<double, 3>& den,
                         double T, double w_p);

  // Prototypes (continuous transfer functions in the comments).
  /// s^2 / (s^2 + 2 zeta wn s + wn^2)
  static Biquad highpass2(double wn, double zeta, double T);
  /// wn^2 / (s^2 + 2 zeta wn s + wn^2)
  static Biquad lowpass2(double wn, double zeta, double T);
  /// 1 / (s^2 + 2 zeta wn s + wn^2)    (high-pass followed by a double integrator)
  static Biquad highpass2_over_s2(double wn, double zeta, double T);
  /// s / (s^2 + 2 zeta wn s + wn^2)    (high-pass followed by one integrator)
  static Biquad highpass2_over_s(double wn, double zeta, double T);
  /// s / (s + wb); wb = 0 gives the identity
  static Biquad highpass1(double wb, double T);

  double step(double x) noexcept {
    const double y = b0_ * x + z1_;
    z1_ = b1_ * x - a1_ * y + z2_;
    z2_ = b2_ * x - a2_ * y;
    return y;
  }
  void reset() noexcept { z1_ = z2_ = 0.0; }
  /// Sets the state to the steady state for a constant input x (DC gain must be finite).
  void settle(double x) noexcept;
  bool finite() const noexcept;

  /// The discrete frequency response H(e^{j w T}) of the realised coefficients.
  std::complex<double> response(double w_rad_s, double T) const;
  std::array<double, 5> coefficients() const { return {b0_, b1_, b2_, a1_, a2_}; }

 private:
  double b0_ = 1.0, b1_ = 0.0, b2_ = 0.0, a1_ = 0.0, a2_ = 0.0;
  double z1_ = 0.0, z2_ = 0.0;
};

/// Continuous (n2 s^2 + n1 s + n0)/(d2 s^2 + d1 s + d0) at s = j w, for tests and docs.
std::complex<double> continuous_response(const std::array<double, 3>& num,
                                         const std::array<double, 3>& den, double w_rad_s);

}  // namespace wavecue::cueing
