// Stewart platform kinematics. The maths is written in include/wavecue/kinematics/stewart.hpp.
#include "wavecue/kinematics/stewart.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/Eigenvalues>

namespace wavecue::kinematics {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;

bool finite_pose(const PlatformPose& q) noexcept {
  return std::isfinite(q.x_m) && std::isfinite(q.y_m) && std::isfinite(q.z_m) &&
         std::isfinite(q.roll_rad) && std::isfinite(q.pitch_rad) && std::isfinite(q.yaw_rad);
}

// Exact rotation exp([w]x) by Rodrigues' formula; series for tiny angles.
Eigen::Matrix3d so3_exp(const Eigen::Vector3d& w) noexcept {
  const double th2 = w.squaredNorm();
  Eigen::Matrix3d K;
  K << 0.0, -w.z(), w.y(), w.z(), 0.0, -w.x(), -w.y(), w.x(), 0.0;
  double a = 0, b = 0;  // sin(th)/th, (1 - cos th)/th^2
  if (th2 < 1e-12) {
    a = 1.0 - th2 / 6.0;
    b = 0.5 - th2 / 24.0;
  } else {
    const double th = std::sqrt(th2);
    a = std::sin(th) / th;
    b = (1.0 - std::cos(th)) / th2;
  }
  return Eigen::Matrix3d::Identity() + a * K + b * K * K;
}

// Squared distance between segments p1-q1 and p2-q2 (Ericson, Real-Time Collision Detection,
// 5.1.9), clamped parameters, robust for parallel and degenerate segments.
double segment_distance(const Eigen::Vector3d& p1, const Eigen::Vector3d& q1,
                        const Eigen::Vector3d& p2, const Eigen::Vector3d& q2) noexcept {
  const Eigen::Vector3d d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  constexpr double eps = 1e-18;
  double s = 0, t = 0;
  if (a <= eps && e <= eps) return r.norm();
  if (a <= eps) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= eps) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2);
      const double denom = a * e - b * b;
      s = denom > eps ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return ((p1 + d1 * s) - (p2 + d2 * t)).norm();
}

}  // namespace

Eigen::Matrix3d rotation_of(const PlatformPose& q) noexcept {
  const double cr = std::cos(q.roll_rad), sr = std::sin(q.roll_rad);
  const double cp = std::cos(q.pitch_rad), sp = std::sin(q.pitch_rad);
  const double cy = std::cos(q.yaw_rad), sy = std::sin(q.yaw_rad);
  Eigen::Matrix3d R;
  R << cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,  //
      sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,   //
      -sp, cp * sr, cp * cr;
  return R;
}

Eigen::Vector3d rpy_of(const Eigen::Matrix3d& R) noexcept {
  const double sp = std::clamp(-R(2, 0), -1.0, 1.0);
  return {std::atan2(R(2, 1), R(2, 2)), std::asin(sp), std::atan2(R(1, 0), R(0, 0))};
}

Eigen::Matrix3d euler_rate_matrix(const PlatformPose& q) noexcept {
  const double cp = std::cos(q.pitch_rad), sp = std::sin(q.pitch_rad);
  const double cy = std::cos(q.yaw_rad), sy = std::sin(q.yaw_rad);
  Eigen::Matrix3d E;
  E << cy * cp, -sy, 0.0,  //
      sy * cp, cy, 0.0,    //
      -sp, 0.0, 1.0;
  return E;
}

const char* to_string(FkStatus s) noexcept {
  switch (s) {
    case FkStatus::kConverged: return "converged";
    case FkStatus::kMaxIterations: return "max_iterations";
    case FkStatus::kSingular: return "singular";
    case FkStatus::kBadInput: return "bad_input";
    case FkStatus::kWrongAssembly: return "wrong_assembly";
  }
  return "unknown";
}

Stewart::Stewart(const PlatformConfig& cfg) : cfg_(cfg) { home_legs_ = inverse(PlatformPose{}); }

LegLengths Stewart::inverse(const PlatformPose& q) const noexcept {
  const Eigen::Matrix3d R = rotation_of(q);
  const Eigen::Vector3d p(q.x_m, q.y_m, q.z_m - cfg_.home_height_m);
  LegLengths l{};
  for (int i = 0; i < kLegCount; ++i) l[i] = (p + R * cfg_.a_P[i] - cfg_.b_F[i]).norm();
  return l;
}

LegLengths Stewart::inverse(const PlatformPose& q,
                            std::array<Eigen::Vector3d, kLegCount>& u_F) const noexcept {
  const Eigen::Matrix3d R = rotation_of(q);
  const Eigen::Vector3d p(q.x_m, q.y_m, q.z_m - cfg_.home_height_m);
  LegLengths l{};
  for (int i = 0; i < kLegCount; ++i) {
    const Eigen::Vector3d s = p + R * cfg_.a_P[i] - cfg_.b_F[i];
    l[i] = s.norm();
    u_F[i] = s / l[i];
  }
  return l;
}

namespace {
// J rows [u_i^T, ((R a_i) x u_i)^T] from p, R.
Matrix6d jacobian_at(const PlatformConfig& c, const Eigen::Vector3d& p, const Eigen::Matrix3d& R,
                     LegLengths* len) noexcept {
  Matrix6d J;
  for (int i = 0; i < kLegCount; ++i) {
    const Eigen::Vector3d Ra = R * c.a_P[i];
    const Eigen::Vector3d s = p + Ra - c.b_F[i];
    const double l = s.norm();
    const Eigen::Vector3d u = s / l;
    J.block<1, 3>(i, 0) = u.transpose();
    J.block<1, 3>(i, 3) = Ra.cross(u).transpose();
    if (len) (*len)[i] = l;
  }
  return J;
}
}  // namespace

Matrix6d Stewart::jacobian(const PlatformPose& q) const noexcept {
  const Eigen::Vector3d p(q.x_m, q.y_m, q.z_m - cfg_.home_height_m);
  return jacobian_at(cfg_, p, rotation_of(q), nullptr);
}

LegLengths Stewart::leg_rates_twist(const PlatformPose& q, const Eigen::Vector3d& v_FP_F,
                                    const Eigen::Vector3d& w_FP_F) const noexcept {
  Vector6d t;
  t << v_FP_F, w_FP_F;
  const Vector6d ld = jacobian(q) * t;
  LegLengths out{};
  for (int i = 0; i < kLegCount; ++i) out[i] = ld[i];
  return out;
}

LegLengths Stewart::leg_rates(const PlatformPose& q, const PlatformPose& q_rate) const noexcept {
  const Eigen::Vector3d v(q_rate.x_m, q_rate.y_m, q_rate.z_m);
  const Eigen::Vector3d w =
      euler_rate_matrix(q) * Eigen::Vector3d(q_rate.roll_rad, q_rate.pitch_rad, q_rate.yaw_rad);
  return leg_rates_twist(q, v, w);
}

double Stewart::condition_number(const PlatformPose& q) const noexcept {
  if (!finite_pose(q)) return kInf;
  Matrix6d J = jacobian(q);
  J.rightCols<3>() /= cfg_.char_length_m;
  // sigma_i^2 are the eigenvalues of J^T J (symmetric, 6x6): cheaper than an SVD (~5x here)
  // and accurate while kappa^2 << 1/eps, i.e. up to kappa ~ 1e6; beyond that it reads +inf or
  // a huge number, which is all a singularity test needs.
  const Matrix6d JtJ = J.transpose() * J;
  const Eigen::SelfAdjointEigenSolver<Matrix6d> es(JtJ, Eigen::EigenvaluesOnly);
  if (es.info() != Eigen::Success) return kInf;
  const Vector6d ev = es.eigenvalues();  // ascending
  const double lmin = ev[0], lmax = ev[5];
  if (!(lmin > 0.0) || !std::isfinite(lmax)) return kInf;
  return std::sqrt(lmax / lmin);
}

FkResult Stewart::forward(const LegLengths& legs, const PlatformPose& guess,
                          const FkOptions& opt) const noexcept {
  FkResult res;
  res.pose = guess;
  res.max_residual_m = kInf;
  for (double l : legs)
    if (!std::isfinite(l) || !(l > 0.0)) {
      res.status = FkStatus::kBadInput;
      return res;
    }
  if (!finite_pose(guess)) {
    res.status = FkStatus::kBadInput;
    return res;
  }

  Eigen::Vector3d p(guess.x_m, guess.y_m, guess.z_m - cfg_.home_height_m);
  Eigen::Matrix3d R = rotation_of(guess);
  const int cap = std::clamp(opt.max_iterations, 0, 1000);
  bool met = false;
  bool singular = false;
  int it = 0;
  double maxr = kInf;
  for (;;) {
    LegLengths l{};
    const Matrix6d J = jacobian_at(cfg_, p, R, &l);
    Vector6d r;
    maxr = 0.0;
    for (int i = 0; i < kLegCount; ++i) {
      r[i] = l[i] - legs[i];
      maxr = std::max(maxr, std::abs(r[i]));
    }
    if (!r.allFinite()) {  // std::max would hide a NaN
      maxr = kInf;
      break;
    }
    if (maxr < opt.tol_m) {  // every leg within tolerance
      met = true;
      break;
    }
    if (it >= cap) break;
    const Eigen::FullPivLU<Matrix6d> lu(J);
    if (!lu.isInvertible()) {
      singular = true;
      break;
    }
    Vector6d d = lu.solve(-r);
    Eigen::Vector3d dp = d.head<3>();
    Eigen::Vector3d dth = d.tail<3>();
    const double np = dp.norm(), nth = dth.norm();
    if (np > opt.max_step_m) dp *= opt.max_step_m / np;
    if (nth > opt.max_step_rad) dth *= opt.max_step_rad / nth;
    p += dp;
    R = so3_exp(dth) * R;
    ++it;
  }

  const Eigen::Vector3d rpy = rpy_of(R);
  res.pose = PlatformPose{p.x(), p.y(), p.z() + cfg_.home_height_m, rpy.x(), rpy.y(), rpy.z()};
  res.iterations = it;
  res.max_residual_m = std::isfinite(maxr) ? maxr : kInf;
  if (met) {
    // Working assembly mode only: platform above the base, not turned over, finite attitude.
    bool ok = p.z() < 0.0 && R(2, 2) > 0.0 && finite_pose(res.pose);
    // Joint cones: other assembly modes of the same six lengths put joints at angles the
    // real joints cannot reach (tens of degrees beyond their limits).
    const double cb = std::cos(std::min(cfg_.base_cone_max_rad + opt.cone_slack_rad, kPi));
    const double cp = std::cos(std::min(cfg_.platform_cone_max_rad + opt.cone_slack_rad, kPi));
    for (int i = 0; ok && i < kLegCount; ++i) {
      const Eigen::Vector3d u = (p + R * cfg_.a_P[i] - cfg_.b_F[i]).normalized();
      ok = u.dot(cfg_.base_axis_F[i]) >= cb && (-u).dot(R * cfg_.platform_axis_P[i]) >= cp;
    }
    res.status = ok ? FkStatus::kConverged : FkStatus::kWrongAssembly;
  } else {
    res.status = singular ? FkStatus::kSingular : FkStatus::kMaxIterations;
  }
  res.converged = res.status == FkStatus::kConverged;
  return res;
}

WorkspaceCheck Stewart::check(const PlatformPose& q) const noexcept {
  return check(q, CheckLevel::kFull);
}

LegLengths Stewart::inverse_and_check(const PlatformPose& q, WorkspaceCheck& w,
                                      CheckLevel level) const noexcept {
  w = check(q, level);
  return w.legs_m;
}

WorkspaceCheck Stewart::check(const PlatformPose& q, CheckLevel level) const noexcept {
  WorkspaceCheck w;
  const bool fin = finite_pose(q);
  const Eigen::Matrix3d R = rotation_of(q);
  const Eigen::Vector3d p(q.x_m, q.y_m, q.z_m - cfg_.home_height_m);

  std::array<Eigen::Vector3d, kLegCount> top;  // platform joints in F
  w.min_stroke_margin_m = kInf;
  w.min_cone_margin_rad = kInf;
  for (int i = 0; i < kLegCount; ++i) {
    top[i] = p + R * cfg_.a_P[i];
    const Eigen::Vector3d s = top[i] - cfg_.b_F[i];
    const double l = s.norm();
    const Eigen::Vector3d u = s / l;
    w.legs_m[i] = l;
    w.stroke_margin_m[i] =
        std::min(l - cfg_.leg_min_m, cfg_.leg_max_m - l) - cfg_.stroke_margin_m;
    w.min_stroke_margin_m = std::min(w.min_stroke_margin_m, w.stroke_margin_m[i]);
    w.base_cone_rad[i] = std::acos(std::clamp(u.dot(cfg_.base_axis_F[i]), -1.0, 1.0));
    w.platform_cone_rad[i] =
        std::acos(std::clamp((-u).dot(R * cfg_.platform_axis_P[i]), -1.0, 1.0));
    w.min_cone_margin_rad = std::min({w.min_cone_margin_rad,
                                      cfg_.base_cone_max_rad - w.base_cone_rad[i],
                                      cfg_.platform_cone_max_rad - w.platform_cone_rad[i]});
  }
  w.min_clearance_m = kInf;
  for (int i = 0; i < kLegCount; ++i)
    for (int j = i + 1; j < kLegCount; ++j) {
      const double gap = segment_distance(cfg_.b_F[i], top[i], cfg_.b_F[j], top[j]) -
                         cfg_.leg_diameter_m - cfg_.leg_clearance_min_m;
      if (gap < w.min_clearance_m) {
        w.min_clearance_m = gap;
        w.closest_legs = {i, j};
      }
    }
  w.condition_checked = level == CheckLevel::kFull;
  w.condition_number = w.condition_checked ? condition_number(q)
                                           : std::numeric_limits<double>::quiet_NaN();

  // Comparisons written so that NaN fails every one of them.
  w.stroke_ok = fin && w.min_stroke_margin_m >= 0.0;
  w.cones_ok = fin && w.min_cone_margin_rad >= 0.0;
  w.clearance_ok = fin && w.min_clearance_m >= 0.0;
  w.condition_ok = w.condition_checked ? fin && w.condition_number <= cfg_.condition_max : true;
  w.reachable = w.stroke_ok && w.cones_ok && w.clearance_ok && w.condition_ok;
  return w;
}

}  // namespace wavecue::kinematics
