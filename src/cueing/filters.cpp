#include "wavecue/cueing/filters.hpp"

#include <cmath>

namespace wavecue::cueing {

namespace {
double prewarp_k(double T, double w_p) {
  if (w_p <= 0.0) return 2.0 / T;
  return w_p / std::tan(w_p * T / 2.0);
}
}  // namespace

Biquad Biquad::bilinear(const std::array<double, 3>& num, const std::array<double, 3>& den,
                        double T, double w_p) {
  const double k = prewarp_k(T, w_p);
  Biquad q;
  if (num[0] == 0.0 && den[0] == 0.0) {
    // First order: (n1 s + n0)/(d1 s + d0), multiply through by (z + 1) only.
    const double b0 = num[1] * k + num[2], b1 = -num[1] * k + num[2];
    const double a0 = den[1] * k + den[2], a1 = -den[1] * k + den[2];
    q.b0_ = b0 / a0;
    q.b1_ = b1 / a0;
    q.a1_ = a1 / a0;
    return q;
  }
  const double k2 = k * k;
  auto map = [&](const std::array<double, 3>& c) {
    return std::array<double, 3>{c[0] * k2 + c[1] * k + c[2], -2.0 * c[0] * k2 + 2.0 * c[2],
                                 c[0] * k2 - c[1] * k + c[2]};
  };
  const auto b = map(num);
  const auto a = map(den);
  q.b0_ = b[0] / a[0];
  q.b1_ = b[1] / a[0];
  q.b2_ = b[2] / a[0];
  q.a1_ = a[1] / a[0];
  q.a2_ = a[2] / a[0];
  return q;
}

Biquad Biquad::highpass2(double wn, double zeta, double T) {
  return bilinear({1.0, 0.0, 0.0}, {1.0, 2.0 * zeta * wn, wn * wn}, T, wn);
}
Biquad Biquad::lowpass2(double wn, double zeta, double T) {
  return bilinear({0.0, 0.0, wn * wn}, {1.0, 2.0 * zeta * wn, wn * wn}, T, wn);
}
Biquad Biquad::highpass2_over_s2(double wn, double zeta, double T) {
  return bilinear({0.0, 0.0, 1.0}, {1.0, 2.0 * zeta * wn, wn * wn}, T, wn);
}
Biquad Biquad::highpass2_over_s(double wn, double zeta, double T) {
  return bilinear({0.0, 1.0, 0.0}, {1.0, 2.0 * zeta * wn, wn * wn}, T, wn);
}
Biquad Biquad::highpass1(double wb, double T) {
  if (wb <= 0.0) return Biquad{};
  return bilinear({0.0, 1.0, 0.0}, {0.0, 1.0, wb}, T, wb);
}

void Biquad::settle(double x) noexcept {
  // Steady state of the TDF-II recursion for constant x: y = G x with
  // G = (b0 + b1 + b2)/(1 + a1 + a2); z2 = b2 x - a2 y; z1 = y - b0 x.
  const double den = 1.0 + a1_ + a2_;
  if (den == 0.0) return;
  const double y = (b0_ + b1_ + b2_) / den * x;
  z2_ = b2_ * x - a2_ * y;
  z1_ = y - b0_ * x;
}

bool Biquad::finite() const noexcept { return std::isfinite(z1_) && std::isfinite(z2_); }

std::complex<double> Biquad::response(double w_rad_s, double T) const {
  const std::complex<double> zi = std::polar(1.0, -w_rad_s * T);  // z^-1
  const std::complex<double> num = b0_ + zi * (b1_ + zi * b2_);
  const std::complex<double> den = 1.0 + zi * (a1_ + zi * a2_);
  return num / den;
}

std::complex<double> continuous_response(const std::array<double, 3>& num,
                                         const std::array<double, 3>& den, double w_rad_s) {
  const std::complex<double> s(0.0, w_rad_s);
  return (num[0] * s * s + num[1] * s + num[2]) / (den[0] * s * s + den[1] * s + den[2]);
}

}  // namespace wavecue::cueing
