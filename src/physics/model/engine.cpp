#include "wavecue/physics/engine.hpp"

#include <algorithm>
#include <cmath>

namespace wavecue::physics {

double engine_torque(const EngineParams& p, double w, double throttle) noexcept {
  const double t = std::clamp(std::fabs(throttle), 0.0, 1.0);
  if (w >= p.max_rad_s) return 0.0;  // rev limiter cuts ignition
  const double full = std::max(0.0, p.torque_full_N_m(std::max(w, 0.0)));
  // Throttle limits the air flow: full-load torque up to the power ceiling a(T) P_full / w
  // (engine.hpp, eq. 7). t == 1 gives exactly tau_full; t == 0 gives nothing (governor only).
  const double flow = t >= 1.0 ? 1.0 : std::pow(t, p.throttle_flow_exponent);
  const double power = p.full_power_W > 0.0 ? p.full_power_W : engine_full_power_W(p);
  const double part = t >= 1.0 ? full : std::min(full, flow * power / std::max(w, 1.0));
  // Idle governor: tops the torque up to hold idle speed (never above full torque).
  const double gov = std::clamp(p.idle_gain_N_m_s_rad * (p.idle_rad_s - w), 0.0, full);
  return std::max(part, gov);
}

double engine_full_power_W(const EngineParams& p) noexcept {
  const PiecewiseLinear& f = p.torque_full_N_m;
  double best = 0.0;
  auto consider = [&](double w) {
    if (w >= 0.0 && w <= p.max_rad_s) best = std::max(best, std::max(0.0, f(w)) * w);
  };
  consider(p.max_rad_s);
  for (std::size_t i = 0; i < f.size(); ++i) {
    consider(f.x(i));
    if (i + 1 < f.size()) {  // tau = a + b w on the segment: P = a w + b w^2, peak -a/(2b)
      const double b = (f.y(i + 1) - f.y(i)) / (f.x(i + 1) - f.x(i));
      const double a = f.y(i) - b * f.x(i);
      if (b < 0.0) {
        const double wp = -a / (2.0 * b);
        if (wp > f.x(i) && wp < f.x(i + 1)) consider(wp);
      }
    }
  }
  // Beyond the last point the table holds its last value: P grows with w up to the limiter.
  return best;
}

double engine_accel(const EngineParams& p, double w, double throttle) noexcept {
  const double tau = engine_torque(p, w, throttle);
  // Constant friction k1 opposes rotation; near standstill it only cancels the drive, so
  // it cannot spin the engine backwards (smooth over 1 rad/s to avoid chatter).
  const double k1 = p.k1_N_m * std::clamp(w, -1.0, 1.0);
  return (tau - k1 - p.k2_N_m_s_rad * w) / (p.inertia_kg_m2 + p.k3_kg_m2);
}

Eigen::Vector3d propeller_force_B(const EngineParams& p, double w, double throttle,
                                  double rudder) noexcept {
  if (!(std::fabs(throttle) >= p.neutral_band)) return Eigen::Vector3d::Zero();  // neutral
  const double gear = throttle < 0.0 ? -1.0 : 1.0;
  const double r = std::clamp(rudder, -p.max_rudder_rad, p.max_rudder_rad);
  const double wh = p.differential_ratio * w * gear;               // (12)
  const double eta = p.efficiency(std::fabs(wh));                  // (13)
  const Eigen::Vector3d d_B(p.steer_y(r), p.steer_x(r), 0.0);       // paper (x,y) -> FRD
  const double k = gear < 0.0 ? p.reverse_factor : 1.0;
  const Eigen::Vector3d F = -eta * std::fabs(wh) * p.advance_N_s_rad * k * gear * d_B;  // (14)
  // Engine trim: the shaft is tilted by phi about y_B; trimmed out (phi > 0) the forward thrust
  // points down as well as ahead, pushing the transom down and the bow up.
  const double c = std::cos(p.thrust_trim_rad), s = std::sin(p.thrust_trim_rad);
  return {c * F.x(), F.y(), s * F.x()};
}

double engine_equilibrium_rad_s(const EngineParams& p, double throttle) noexcept {
  double lo = 0.0, hi = p.max_rad_s * 1.5;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (engine_accel(p, mid, throttle) > 0.0) lo = mid; else hi = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace wavecue::physics
