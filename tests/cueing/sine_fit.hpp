#pragma once
// Measures the gain and phase of a discrete system at one frequency by running a sine through
// it (the way one would on a bench): settle, then least-squares fit y = A sin + B cos over an
// integer number of periods.
#include <cmath>
#include <complex>
#include <numbers>

namespace wavecue::cueing::test {

/// `sys(x)` is called once per sample with the input and returns the output.
template <class Sys>
std::complex<double> measure_response(Sys&& sys, double w_rad_s, double T, double settle_s) {
  const double period = 2 * std::numbers::pi / w_rad_s;
  const int n_periods = period > 20.0 ? 2 : (period > 2.0 ? 4 : 20);
  const long n_settle = std::lround(settle_s / T);
  const long n_meas = std::lround(n_periods * period / T);
  double ss = 0, sc = 0, cc = 0, ys = 0, yc = 0;
  for (long k = 0; k < n_settle + n_meas; ++k) {
    const double t = static_cast<double>(k) * T;
    const double s = std::sin(w_rad_s * t), c = std::cos(w_rad_s * t);
    const double y = sys(s);
    if (k >= n_settle) {
      ss += s * s;
      sc += s * c;
      cc += c * c;
      ys += y * s;
      yc += y * c;
    }
  }
  // Solve [ss sc; sc cc][A B]' = [ys yc]'; y = A sin + B cos = Im((A + jB) e^{jwt}).
  const double det = ss * cc - sc * sc;
  const double A = (ys * cc - yc * sc) / det, B = (yc * ss - ys * sc) / det;
  return {A, B};  // gain |A + jB|, phase arg(A + jB) relative to the input sine
}

}  // namespace wavecue::cueing::test
