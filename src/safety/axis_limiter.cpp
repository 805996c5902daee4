// Discrete, jerk-limited look-ahead limiter for one axis. Maths: axis_limiter.hpp.
#include "wavecue/safety/axis_limiter.hpp"

#include <algorithm>
#include <cmath>

namespace wavecue::safety {
namespace {

// Position and velocity of the plan's ramp phase after i samples (header formulas).
inline double ramp_v(double v, double alpha, double d, double T, double i) noexcept {
  return v + T * (i * alpha - d * i * (i - 1.0) * 0.5);
}
inline double ramp_x(double x, double v, double alpha, double d, double T, double i) noexcept {
  return x + T * i * v + T * T * (alpha * i * (i + 1.0) * 0.5 - d * (i - 1.0) * i * (i + 1.0) / 6.0);
}
inline double sgn(double e) noexcept { return e > 0.0 ? 1.0 : (e < 0.0 ? -1.0 : 0.0); }

}  // namespace

PlanPeak upper_plan_peak(double x, double v, double alpha, double d, double b_max,
                         double T) noexcept {
  PlanPeak p;
  // First sample (i = 1) is always part of the plan: a_1 = alpha.
  const double v1 = v + alpha * T;
  p.v = v1;
  p.x = x + T * v1;
  if (alpha < -b_max) {
    // Ramp UP toward -B: a_i = alpha + (i-1) d < -B for i <= n. Every a_i < 0, so v only
    // falls (peak velocity = v1) and x peaks at the last sample with v_i > 0.
    const double n = std::ceil((-b_max - alpha) / d);
    auto vr = [&](double i) { return v + T * (i * alpha + d * i * (i - 1.0) * 0.5); };
    auto xr = [&](double i) {
      return x + T * i * v + T * T * (alpha * i * (i + 1.0) * 0.5 + d * (i - 1.0) * i * (i + 1.0) / 6.0);
    };
    const double vn = vr(n), xn = xr(n);
    if (vn > 0.0) {
      const double js = std::ceil(vn / (b_max * T)) - 1.0;
      for (double j = std::max(0.0, js - 1.0); j <= js + 1.0; j += 1.0)
        p.x = std::max(p.x, xn + T * (j * vn - b_max * T * j * (j + 1.0) * 0.5));
    } else if (v1 > 0.0) {
      // Smaller root of (dT/2) i^2 + T (alpha - d/2) i + v = 0 (v_i falling through zero).
      const double b = alpha - 0.5 * d;
      const double disc = std::max(0.0, b * b - 2.0 * d * v / T);
      const double im = (-b - std::sqrt(disc)) / d;
      const double is = std::clamp(std::ceil(im) - 1.0, 1.0, n);
      for (double i = std::max(1.0, is - 1.0); i <= std::min(n, is + 1.0); i += 1.0)
        p.x = std::max(p.x, xr(i));
    }
    return p;
  }
  // Ramp DOWN toward -B: n = number of ramp samples (a_i = alpha - (i-1) d > -B).
  const double n = alpha > -b_max ? std::ceil((alpha + b_max) / d) : 0.0;
  // Peak velocity: last ramp sample with a_i > 0, i = ceil(alpha/d) (neighbours for rounding).
  if (alpha > 0.0 && n >= 1.0) {
    const double k = std::min(n, std::ceil(alpha / d));
    for (double i = std::max(1.0, k - 1.0); i <= std::min(n, k + 1.0); i += 1.0)
      p.v = std::max(p.v, ramp_v(v, alpha, d, T, i));
  }
  // Peak position: at the last sample with v_i > 0.
  const double vn = ramp_v(v, alpha, d, T, n);
  const double xn = ramp_x(x, v, alpha, d, T, n);
  if (vn > 0.0) {
    // In the hold phase (a = -B): v_{n+j} = vn - j B T > 0  <=>  j < vn / (B T).
    const double js = std::ceil(vn / (b_max * T)) - 1.0;
    for (double j = std::max(0.0, js - 1.0); j <= js + 1.0; j += 1.0) {
      const double xj = xn + T * (j * vn - b_max * T * j * (j + 1.0) * 0.5);
      if (j >= 1.0 || n >= 1.0) p.x = std::max(p.x, xj);
    }
  } else if (n >= 1.0) {
    // In the ramp phase: larger root of -(dT/2) i^2 + T (alpha + d/2) i + v = 0.
    const double b = alpha + 0.5 * d;
    const double disc = b * b + 2.0 * d * v / T;
    if (disc >= 0.0) {
      const double ip = (b + std::sqrt(disc)) / d;
      const double is = std::clamp(std::ceil(ip) - 1.0, 1.0, n);
      for (double i = std::max(1.0, is - 1.0); i <= std::min(n, is + 1.0); i += 1.0)
        p.x = std::max(p.x, ramp_x(x, v, alpha, d, T, i));
    }
  }
  return p;
}

double worst_plan_excursion(const AxisLimits& lim, double T) noexcept {
  const double d = lim.j_max * T;
  const double alpha = std::max(lim.a_max - d, -lim.b_max);
  return upper_plan_peak(0.0, lim.v_max, alpha, d, lim.b_max, T).x;
}

double upper_plan_x(double x, double v, double alpha, double d, double b_max, double T,
                    double i) noexcept {
  if (i <= 0.0) return x;
  if (alpha < -b_max) {
    const double n = std::ceil((-b_max - alpha) / d);
    auto vr = [&](double k) { return v + T * (k * alpha + d * k * (k - 1.0) * 0.5); };
    auto xr = [&](double k) {
      return x + T * k * v + T * T * (alpha * k * (k + 1.0) * 0.5 + d * (k - 1.0) * k * (k + 1.0) / 6.0);
    };
    if (i <= n) return xr(i);
    const double j = i - n, vn = vr(n);
    return xr(n) + T * (j * vn - b_max * T * j * (j + 1.0) * 0.5);
  }
  const double n = alpha > -b_max ? std::ceil((alpha + b_max) / d) : 0.0;
  if (i <= n) return ramp_x(x, v, alpha, d, T, i);
  const double j = i - n, vn = ramp_v(v, alpha, d, T, n);
  return ramp_x(x, v, alpha, d, T, n) + T * (j * vn - b_max * T * j * (j + 1.0) * 0.5);
}

double upper_plan_stop_index(double v, double alpha, double d, double b_max, double T) noexcept {
  // Samples until v <= 0 under the plan: at most (ramp) + (hold) samples, closed form bound.
  const double ramp = alpha > -b_max ? std::ceil((alpha + b_max) / d) : std::ceil((-b_max - alpha) / d);
  const double v_ramp_max = v + std::max(0.0, alpha) * std::max(0.0, alpha) / (2.0 * d / T) + std::fabs(alpha) * T;
  return ramp + std::max(0.0, std::ceil(std::max(0.0, v_ramp_max) / (b_max * T)));
}

void AxisLimiter::configure(const AxisLimits& lim, double T) noexcept {
  lim_ = lim;
  T_ = T;
  d_ = lim.j_max * T;
}

void AxisLimiter::set_box(double x_lo, double x_hi) noexcept {
  lim_.x_lo = x_lo;
  lim_.x_hi = x_hi;
}

bool AxisLimiter::reset(double x) noexcept {
  if (!std::isfinite(x) || x < lim_.x_lo || x > lim_.x_hi) return false;
  x_ = x;
  v_ = 0.0;
  a_ = 0.0;
  return true;
}

// The state is re-derived from the emitted samples each cycle, so rounding does not
// accumulate; it is ~1e-13 relative. The tests allow 1e-12 of slack for it (the monitor that
// certifies the output allows 1e-9).
namespace {
constexpr double kSlack = 1e-12;
}

bool AxisLimiter::upper_ok(double alpha) const noexcept {
  const PlanPeak p = upper_plan_peak(x_, v_, alpha, d_, lim_.b_max, T_);
  return p.x <= lim_.x_hi + kSlack * (lim_.x_hi - lim_.x_lo) && p.v <= lim_.v_max * (1.0 + kSlack);
}

bool AxisLimiter::lower_ok(double alpha) const noexcept {
  const PlanPeak p = upper_plan_peak(-x_, -v_, -alpha, d_, lim_.b_max, T_);
  return p.x <= -lim_.x_lo + kSlack * (lim_.x_hi - lim_.x_lo) && p.v <= lim_.v_max * (1.0 + kSlack);
}

bool AxisLimiter::is_safe_in(double lo, double hi) const noexcept {
  const PlanPeak up = upper_plan_peak(x_, v_, up_brake(), d_, lim_.b_max, T_);
  const PlanPeak dn = upper_plan_peak(-x_, -v_, -down_brake(), d_, lim_.b_max, T_);
  return x_ >= lo && x_ <= hi && up.x <= hi && up.v <= lim_.v_max && dn.x <= -lo &&
         dn.v <= lim_.v_max;
}

void AxisLimiter::admissible(double& lo, double& hi) noexcept {
  lo = std::max(a_ - d_, -lim_.a_max);
  hi = std::min(a_ + d_, lim_.a_max);
}

double AxisLimiter::clamp_admissible(double want) noexcept {
  const double aL = std::max(a_ - d_, -lim_.a_max);
  const double aH = std::min(a_ + d_, lim_.a_max);
  const double w = std::clamp(want, aL, aH);
  const bool up = upper_ok(w);
  const bool dn = lower_ok(w);
  if (up && dn) return w;
  ++stats_.shaped;
  const double ub = up_brake(), db = down_brake();
  const double brake_side = v_ >= 0.0 ? ub : db;
  if (!up && !dn) {
    ++stats_.conflicts;
    return brake_side;
  }
  constexpr int kBisect = 12;
  if (!up) {
    // u* in [ub, w): ub is the upper plan's own next sample, admissible by invariance.
    if (!upper_ok(ub) || ub > w) {
      ++stats_.conflicts;
      return ub;
    }
    double lo = ub, hi = w;
    for (int k = 0; k < kBisect; ++k) {
      const double mid = 0.5 * (lo + hi);
      (upper_ok(mid) ? lo : hi) = mid;
    }
    if (!lower_ok(lo)) {
      ++stats_.conflicts;
      return brake_side;
    }
    return lo;
  }
  if (!lower_ok(db) || db < w) {
    ++stats_.conflicts;
    return db;
  }
  double lo = w, hi = db;
  for (int k = 0; k < kBisect; ++k) {
    const double mid = 0.5 * (lo + hi);
    (lower_ok(mid) ? hi : lo) = mid;
  }
  if (!upper_ok(hi)) {
    ++stats_.conflicts;
    return brake_side;
  }
  return hi;
}

double AxisLimiter::choose(double x_star, double v_star, bool velocity_only) noexcept {
  const double A = lim_.a_max, J = lim_.j_max, T = T_;
  const double aL = std::max(a_ - d_, -A);
  const double aH = std::min(a_ + d_, A);
  double want;
  // 1. dead-beat: land exactly on the target (or on v = 0) this cycle.
  const double a0 = velocity_only ? -v_ / T : ((x_star - x_) / T - v_) / T;
  if (a0 >= aL && a0 <= aH) {
    want = a0;
  } else {
    // 2. cascaded law: position error -> wanted velocity -> wanted acceleration.
    double v_ref = 0.0;
    if (!velocity_only) {
      const double e = x_star - x_;
      const double At = 0.5 * A;
      constexpr double kLinearGain_per_s = 20.0;  // linear zone near the target, no chatter
      v_ref = v_star + sgn(e) * std::min(std::sqrt(2.0 * At * std::fabs(e)),
                                         kLinearGain_per_s * std::fabs(e));
      v_ref = std::clamp(v_ref, -lim_.v_max, lim_.v_max);
    }
    const double dv = v_ref - v_;
    const double Jt = 0.5 * J;
    want = sgn(dv) * std::min({A, std::sqrt(2.0 * Jt * std::fabs(dv)), std::fabs(dv) / T});
  }
  return clamp_admissible(want);
}

double AxisLimiter::brake() noexcept { return choose(x_, 0.0, true); }

double AxisLimiter::up_brake() const noexcept {
  // Move a toward -B by at most d (the upper plan's next sample).
  return a_ > -lim_.b_max ? std::max(a_ - d_, -lim_.b_max) : std::min(a_ + d_, -lim_.b_max);
}

double AxisLimiter::down_brake() const noexcept {
  return a_ < lim_.b_max ? std::min(a_ + d_, lim_.b_max) : std::max(a_ - d_, lim_.b_max);
}

double AxisLimiter::plan_brake() const noexcept {
  if (v_ > 0.0) return up_brake();
  if (v_ < 0.0) return down_brake();
  return std::clamp(0.0, std::max(a_ - d_, -lim_.a_max), std::min(a_ + d_, lim_.a_max));
}

double AxisLimiter::path_offset(double alpha, double i) const noexcept {
  const double v1 = v_ + alpha * T_;
  const double x1 = x_ + v1 * T_;
  // The plan stops at its peak; beyond the peak index the position is held at the peak.
  if (v1 > 0.0 || (v1 == 0.0 && alpha > 0.0)) {
    const double a2 = alpha > -lim_.b_max ? std::max(alpha - d_, -lim_.b_max)
                                          : std::min(alpha + d_, -lim_.b_max);
    const double peak = upper_plan_peak(x1, v1, a2, d_, lim_.b_max, T_).x;
    return std::min(peak, upper_plan_x(x1, v1, a2, d_, lim_.b_max, T_, i)) - x1;
  }
  if (v1 < 0.0 || alpha < 0.0) {
    const double a2 = alpha < lim_.b_max ? std::min(alpha + d_, lim_.b_max)
                                         : std::max(alpha - d_, lim_.b_max);
    const double peak = upper_plan_peak(-x1, -v1, -a2, d_, lim_.b_max, T_).x;
    return -(std::min(peak, upper_plan_x(-x1, -v1, -a2, d_, lim_.b_max, T_, i)) + x1);
  }
  return 0.0;
}

double AxisLimiter::stop_samples(double alpha) const noexcept {
  const double v1 = v_ + alpha * T_;
  if (v1 >= 0.0) return upper_plan_stop_index(v1, alpha, d_, lim_.b_max, T_);
  return upper_plan_stop_index(-v1, -alpha, d_, lim_.b_max, T_);
}

double AxisLimiter::stop_offset(double alpha) const noexcept {
  // State after emitting alpha, then the plan in the direction of motion from there.
  const double v1 = v_ + alpha * T_;
  const double x1 = x_ + v1 * T_;
  if (v1 > 0.0 || (v1 == 0.0 && alpha > 0.0)) {
    const double a2 = alpha > -lim_.b_max ? std::max(alpha - d_, -lim_.b_max)
                                          : std::min(alpha + d_, -lim_.b_max);
    return std::max(0.0, upper_plan_peak(x1, v1, a2, d_, lim_.b_max, T_).x - x1);
  }
  if (v1 < 0.0 || alpha < 0.0) {
    const double a2 = alpha < lim_.b_max ? std::min(alpha + d_, lim_.b_max)
                                         : std::max(alpha - d_, lim_.b_max);
    return -std::max(0.0, upper_plan_peak(-x1, -v1, -a2, d_, lim_.b_max, T_).x + x1);
  }
  return 0.0;
}

double AxisLimiter::apply(double alpha) noexcept {
  const double x_new = x_ + (v_ + alpha * T_) * T_;
  // Keep the state equal to the differences of the emitted samples.
  const double v_new = (x_new - x_) / T_;
  a_ = (v_new - v_) / T_;
  v_ = v_new;
  x_ = x_new;
  return x_;
}

double AxisLimiter::step(double x_star, double v_star, bool velocity_only) noexcept {
  return apply(choose(x_star, v_star, velocity_only));
}

}  // namespace wavecue::safety
