#pragma once
// Piecewise-linear function y(x) over strictly increasing breakpoints, clamped at both ends
// (constant extrapolation). The paper's Table 2 functions are all of this kind.
//
//   y(x) = y_0                                 x <= x_0
//        = y_k + (y_{k+1}-y_k)(x-x_k)/(x_{k+1}-x_k)   x_k <= x <= x_{k+1}
//        = y_{n-1}                             x >= x_{n-1}
//
// Fixed capacity so evaluation never allocates; lookup is a bounded linear scan (n <= 16).

#include <array>
#include <cstddef>
#include <span>
#include <stdexcept>
#include <string>

namespace wavecue {

class PiecewiseLinear {
 public:
  static constexpr std::size_t kMaxPoints = 16;

  PiecewiseLinear() = default;
  /// Throws std::invalid_argument if xs/ys differ in size, have < 1 or > kMaxPoints points,
  /// hold a non-finite value, or xs is not strictly increasing. (Load time only.)
  PiecewiseLinear(std::span<const double> xs, std::span<const double> ys);

  double operator()(double x) const noexcept;
  std::size_t size() const noexcept { return n_; }
  double x(std::size_t i) const noexcept { return x_[i]; }
  double y(std::size_t i) const noexcept { return y_[i]; }

 private:
  std::array<double, kMaxPoints> x_{};
  std::array<double, kMaxPoints> y_{};
  std::size_t n_ = 0;
};

}  // namespace wavecue
