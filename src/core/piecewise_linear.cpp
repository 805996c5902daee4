#include "wavecue/core/piecewise_linear.hpp"

#include <cmath>

namespace wavecue {

PiecewiseLinear::PiecewiseLinear(std::span<const double> xs, std::span<const double> ys) {
  if (xs.size() != ys.size()) throw std::invalid_argument("x and y columns differ in length");
  if (xs.empty() || xs.size() > kMaxPoints)
    throw std::invalid_argument("needs 1 to " + std::to_string(kMaxPoints) + " points, has " +
                                std::to_string(xs.size()));
  for (std::size_t i = 0; i < xs.size(); ++i) {
    if (!std::isfinite(xs[i]) || !std::isfinite(ys[i]))
      throw std::invalid_argument("point " + std::to_string(i) + " is not finite");
    if (i > 0 && !(xs[i] > xs[i - 1]))
      throw std::invalid_argument("x must be strictly increasing (point " + std::to_string(i) +
                                  ")");
    x_[i] = xs[i];
    y_[i] = ys[i];
  }
  n_ = xs.size();
}

double PiecewiseLinear::operator()(double x) const noexcept {
  if (n_ == 0) return 0.0;
  if (!(x > x_[0])) return std::isnan(x) ? x : y_[0];
  for (std::size_t k = 1; k < n_; ++k) {
    if (x <= x_[k]) {
      const double t = (x - x_[k - 1]) / (x_[k] - x_[k - 1]);
      return y_[k - 1] + t * (y_[k] - y_[k - 1]);
    }
  }
  return y_[n_ - 1];
}

}  // namespace wavecue
