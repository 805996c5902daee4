#include "wavecue/cueing/manoeuvres.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <stdexcept>

namespace wavecue::cueing {

namespace {

constexpr double kPi = std::numbers::pi;

/// 0 before t0, 1 after t0 + dur, cosine blend in between (C1-smooth).
double ramp(double t, double t0, double dur) {
  if (t <= t0) return 0.0;
  if (t >= t0 + dur) return 1.0;
  return 0.5 - 0.5 * std::cos(kPi * (t - t0) / dur);
}
double bump(double t, double tc, double width) {
  const double u = (t - tc) / width;
  return std::exp(-0.5 * u * u);
}

struct Kinematics {
  std::function<double(double)> psi, V, z, phi, theta;  // heading, speed, heave, roll, pitch
  std::function<double(double)> dV;  // analytic acceleration where known (else numeric)
};

double d1(const std::function<double(double)>& f, double t) {
  const double h = 1e-4;
  return (f(t + h) - f(t - h)) / (2 * h);
}
double d2(const std::function<double(double)>& f, double t) {
  const double h = 1e-3;
  return (f(t + h) - 2 * f(t) + f(t - h)) / (h * h);
}

std::vector<MotionCue> build(const Kinematics& k, double duration_s, double T) {
  const double g = kGravity_m_s2;
  const auto n = static_cast<std::size_t>(std::llround(duration_s / T)) + 1;
  std::vector<MotionCue> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * T;
    const double psi = k.psi(t), V = k.V(t), phi = k.phi(t), th = k.theta(t);
    const double dpsi = d1(k.psi, t), dV = k.dV ? k.dV(t) : d1(k.V, t);
    const double aW[3] = {dV * std::cos(psi) - V * dpsi * std::sin(psi),
                          dV * std::sin(psi) + V * dpsi * std::cos(psi), d2(k.z, t)};
    const double fW[3] = {aW[0], aW[1], aW[2] - g};
    const double cf = std::cos(phi), sf = std::sin(phi), ct = std::cos(th), st = std::sin(th);
    const double cp = std::cos(psi), sp = std::sin(psi);
    const double R[3][3] = {{cp * ct, cp * st * sf - sp * cf, cp * st * cf + sp * sf},
                            {sp * ct, sp * st * sf + cp * cf, sp * st * cf - cp * sf},
                            {-st, ct * sf, ct * cf}};
    MotionCue c;
    c.t = static_cast<time_ns>(std::llround(t * 1e9));
    for (int j = 0; j < 3; ++j)
      c.f_H_H[static_cast<std::size_t>(j)] = R[0][j] * fW[0] + R[1][j] * fW[1] + R[2][j] * fW[2];
    const double dphi = d1(k.phi, t), dth = d1(k.theta, t);
    c.w_WH_H = {dphi - st * dpsi, cf * dth + sf * ct * dpsi, -sf * dth + cf * ct * dpsi};
    // attitude quaternion (ZYX), for logs
    const double c1 = std::cos(psi / 2), s1 = std::sin(psi / 2), c2 = std::cos(th / 2),
                 s2 = std::sin(th / 2), c3 = std::cos(phi / 2), s3 = std::sin(phi / 2);
    c.q_WH = {c1 * c2 * c3 + s1 * s2 * s3, c1 * c2 * s3 - s1 * s2 * c3,
              c1 * s2 * c3 + s1 * c2 * s3, s1 * c2 * c3 - c1 * s2 * s3};
    out.push_back(c);
  }
  return out;
}

auto zero = [](double) { return 0.0; };

}  // namespace

std::vector<std::string> manoeuvre_names() {
  return {"rest", "surge_step", "acceleration", "braking", "turn", "waves"};
}

Manoeuvre make_manoeuvre(std::string_view name, double T) {
  Manoeuvre m;
  m.name = std::string(name);
  m.sample_period_s = T;
  Kinematics k{zero, zero, zero, zero, zero, nullptr};
  double duration = 30.0;
  const double deg = kPi / 180.0;

  if (name == "rest") {
    m.description = "boat at rest, level: f = (0,0,-g), w = 0";
    duration = 20.0;
  } else if (name == "surge_step") {
    m.description = "sustained 1.5 m/s^2 forward acceleration from t = 1 s (0.2 s ramp), level";
    const double a = 1.5;
    k.dV = [a](double t) { return a * ramp(t, 1.0, 0.2); };
    k.V = [a](double t) {  // integral of the ramp: close enough for the centripetal-free case
      return t <= 1.0 ? 0.0 : a * std::max(0.0, t - 1.1);
    };
    duration = 40.0;
  } else if (name == "acceleration") {
    m.description =
        "0 to 25 kn: V = 13.5 (1 - e^(-0.3 t')) m/s from t = 1 s, bow rise to 8 deg at 3 s, "
        "planing trim 3 deg";
    const double Vf = 13.5, b = 0.3;
    k.dV = [=](double t) {
      const double tp = t - 1.0;
      return tp <= 0 ? 0.0 : Vf * b * std::exp(-b * tp) * ramp(t, 1.0, 0.5);
    };
    k.V = [=](double t) { return t <= 1.0 ? 0.0 : Vf * (1 - std::exp(-b * (t - 1.0))); };
    k.theta = [=](double t) { return deg * (3.0 * ramp(t, 1.0, 3.0) + 5.0 * bump(t, 3.0, 0.8)); };
    duration = 30.0;
  } else if (name == "braking") {
    m.description =
        "25 to 0 kn: throttle off at t = 1 s, V = 12.9 e^(-0.35 t') m/s, bow drops from 3 deg "
        "trim to -2 deg, then rises 2 deg as the stern wave passes";
    const double V0 = 12.86, b = 0.35;
    k.dV = [=](double t) {
      const double tp = t - 1.0;
      return tp <= 0 ? 0.0 : -V0 * b * std::exp(-b * tp) * ramp(t, 1.0, 0.4);
    };
    k.V = [=](double t) { return t <= 1.0 ? V0 : V0 * std::exp(-b * (t - 1.0)); };
    k.theta = [=](double t) {
      return deg * (3.0 * (1.0 - ramp(t, 1.0, 1.5)) - 2.0 * bump(t, 2.6, 0.7) +
                    2.0 * bump(t, 5.0, 1.0));
    };
    duration = 30.0;
  } else if (name == "turn") {
    m.description =
        "360 deg turn to starboard at 15 kn, radius 25 m (r = 0.31 rad/s), entry/exit 1.5 s, "
        "heel 8 deg into the turn (starboard down), trim 2 deg";
    const double V = 15 * kKnot_m_s, r = V / 25.0, te = 1.5, t0 = 1.0;
    const double t_full = 2 * kPi / r;  // time at full rate for 360 deg incl. ramps
    const double t1 = t0 + t_full;      // start of exit ramp
    auto env = [=](double t) { return ramp(t, t0, te) - ramp(t, t1, te); };
    // psi = integral of r*env: numeric-free closed form of the cosine ramp integral
    auto ramp_int = [=](double t, double a) {
      if (t <= a) return 0.0;
      if (t >= a + te) return (t - a) - te / 2;
      const double u = t - a;
      return 0.5 * u - 0.5 * te / kPi * std::sin(kPi * u / te);
    };
    k.psi = [=](double t) { return r * (ramp_int(t, t0) - ramp_int(t, t1)); };
    k.V = [=](double) { return V; };
    k.dV = [](double) { return 0.0; };
    k.phi = [=](double t) { return 8.0 * deg * env(t); };
    k.theta = [=](double) { return 2.0 * deg; };
    duration = t1 + te + 6.0;
  } else if (name == "waves") {
    m.description =
        "20 kn cruise in waves: heave 0.25 m at 0.3 Hz + 0.05 m at 1 Hz, pitch 4 deg at 0.4 Hz "
        "+ 1 deg at 0.8 Hz, roll 3 deg at 0.25 Hz + 1 deg at 0.6 Hz (3 s fade-in)";
    const double w = 2 * kPi;
    k.V = [](double) { return 20 * kKnot_m_s; };
    k.dV = [](double) { return 0.0; };
    k.z = [=](double t) {
      return ramp(t, 0.0, 3.0) * (0.25 * std::sin(w * 0.3 * t) + 0.05 * std::sin(w * 1.0 * t + 1.0));
    };
    k.theta = [=](double t) {
      return deg * ramp(t, 0.0, 3.0) *
             (4.0 * std::sin(w * 0.4 * t + 0.5) + 1.0 * std::sin(w * 0.8 * t + 2.0));
    };
    k.phi = [=](double t) {
      return deg * ramp(t, 0.0, 3.0) *
             (3.0 * std::sin(w * 0.25 * t + 1.3) + 1.0 * std::sin(w * 0.6 * t + 0.2));
    };
    duration = 40.0;
  } else {
    throw std::invalid_argument("unknown manoeuvre '" + std::string(name) +
                                "' (known: rest, surge_step, acceleration, braking, turn, waves)");
  }
  m.cues = build(k, duration, T);
  return m;
}

}  // namespace wavecue::cueing
