#pragma once
// Stewart (6-UPS / 6-SPS) platform kinematics: inverse, Jacobian and leg rates, forward by
// Newton-Raphson, singularity measure and workspace check. Geometry: platform_config.hpp.
//
// NOTATION  b_i base joint i in F; a_i platform joint i in P; pose q = (x, y, z, roll, pitch,
// yaw) is the displacement from home, so p = p_FP = (x, y, z - h) with h = home_height_m and
// R = R_FP = Rz(yaw)·Ry(pitch)·Rx(roll).
//
// INVERSE (closed form)   s_i = p + R·a_i - b_i,   l_i = |s_i|,   u_i = s_i / l_i.
//
// JACOBIAN  For a platform twist (v, w) = (v_FP_F, w_FP_F) — linear velocity of P's origin and
// angular velocity of P, BOTH in F (w is the body's angular velocity, NOT Euler rates):
//     dl_i/dt = u_i·(v + w × R a_i) = [u_iᵀ, ((R a_i) × u_i)ᵀ] · (v; w)
// so J (6×6) has rows [u_iᵀ, ((R a_i) × u_i)ᵀ] and l̇ = J (v; w).
// Euler rates (roll̇, pitcḣ, yaẇ) map to w by w = E(q)·(roll̇, pitcḣ, yaẇ) with, for ZYX,
//     E = [ cψ·cθ  -sψ  0 ;  sψ·cθ  cψ  0 ;  -sθ  0  1 ]       (ψ yaw, θ pitch)
// leg_rates(pose, pose_rate) takes Euler rates (the derivative of a PlatformPose) and applies
// E; leg_rates_twist() takes (v, w) directly.
//
// SINGULARITY MEASURE  κ = σ_max/σ_min of J·diag(1, 1, 1, 1/L, 1/L, 1/L) (L = char_length_m,
// default the platform joint radius), which makes all six columns metres per metre so κ does
// not depend on the choice of angle unit. κ → ∞ at a singular pose. Computed as
// sqrt(λ_max/λ_min) of Jsᵀ·Js (self-adjoint eigen solver, fixed size).
//
// FORWARD (Newton-Raphson, as LinuxCNC genhexkins but with the rotation-correct step)
//   state (p, R), start from the guess (normally the previous pose), target lengths L_i:
//     repeat k = 1..max_iterations:
//       r_i = |p + R a_i - b_i| - L_i                         residual, each leg
//       if max_i |r_i| < tol_m: converged (the test is on EVERY leg, not a norm)
//       solve J(p, R)·(δp; δθ) = -r     (LU with full pivoting; fails if J is singular)
//       clamp the step to max_step_m / max_step_rad (keeps a poor guess from jumping)
//       p ← p + δp,   R ← exp([δθ]×)·R                       (Rodrigues, exact rotation)
//   The angular unknown δθ is a small rotation in F, which is exactly what J's angular columns
//   differentiate with respect to: first-order correct at any attitude. (genhexkins adds δθ
//   to roll-pitch-yaw, which is only right near zero angles.) Roll-pitch-yaw are read off R
//   at the end. A result is `converged` only if every |r_i| < tol_m AND the pose is in the
//   working assembly mode (platform above the base, tilt below 90°, attitude finite, every
//   joint within its cone limit + cone_slack_rad); else
//   `converged` is false and `status` says why — a wrong pose is never reported as converged.
//
// WORKSPACE CHECK  (each with a margin value, > 0 is inside, and a flag)
//   stroke    margin_i = min(l_i - l_min, l_max - l_i) - stroke_margin_m
//   cones     angle between u_i and the joint axis (base axis in F; platform axis R·axis_P),
//             margin = cone_max - angle
//   clearance min over the 15 leg pairs of the segment-segment distance between leg axes,
//             minus leg_diameter_m, minus leg_clearance_min_m
//   condition κ ≤ condition_max
//   reachable = all four flags (and a finite pose).
//   CheckLevel::kFast skips the condition number (the 6×6 eigen solve, ~2/3 of a full check):
//   stroke, cones and clearance are computed exactly as by the full check (same code, same
//   flags); condition_checked = false, condition_number = NaN, condition_ok = true and
//   reachable = stroke_ok && cones_ok && clearance_ok. inverse_and_check() returns the leg
//   lengths of IK and the check from ONE evaluation of R and the six leg vectors.
//
// REAL TIME  Every member function is noexcept, allocation-free (Eigen fixed-size only) and
// bounded; the object is built once from a PlatformConfig and never changes.

#include <array>
#include <cstdint>

#include <Eigen/Core>

#include "wavecue/core/types.hpp"
#include "wavecue/kinematics/platform_config.hpp"

namespace wavecue::kinematics {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

/// Rotation R_FP of a pose: Rz(yaw)·Ry(pitch)·Rx(roll).
Eigen::Matrix3d rotation_of(const PlatformPose& q) noexcept;
/// Roll, pitch, yaw (ZYX) of a rotation; pitch in [-90°, 90°].
Eigen::Vector3d rpy_of(const Eigen::Matrix3d& R) noexcept;
/// E(q) with w_FP_F = E·(roll̇, pitcḣ, yaẇ).
Eigen::Matrix3d euler_rate_matrix(const PlatformPose& q) noexcept;

enum class FkStatus : std::uint8_t {
  kConverged = 0,      // every |residual| < tol_m, working assembly mode
  kMaxIterations,      // iteration cap reached without meeting the tolerance
  kSingular,           // J could not be inverted at some iterate
  kBadInput,           // a leg length or the guess is not finite / not positive
  kWrongAssembly,      // residuals met, but another assembly mode: platform below the base,
                       // tilted over 90°, or a joint far beyond its cone (impossible)
};
const char* to_string(FkStatus s) noexcept;

struct FkOptions {
  int max_iterations = 30;     // hard cap; each iteration is one 6×6 solve
  double tol_m = 1e-11;        // on EVERY leg: max_i |l_i(pose) - L_i| < tol_m
  double max_step_m = 0.05;    // per-iteration clamp on |δp|
  double max_step_rad = 0.2;   // per-iteration clamp on |δθ|
  // A solution with any joint further than this beyond its cone limit is another assembly
  // mode of the same legs (the mechanism cannot be there): reported kWrongAssembly.
  double cone_slack_rad = 0.26;  // 15°
};

struct FkResult {
  PlatformPose pose{};          // best iterate (valid only if converged)
  int iterations = 0;           // Newton steps taken
  bool converged = false;
  double max_residual_m = 0;    // max_i |l_i(pose) - L_i| at `pose`
  FkStatus status = FkStatus::kMaxIterations;
};

struct WorkspaceCheck {
  LegLengths legs_m{};
  std::array<double, kLegCount> stroke_margin_m{};     // > 0 inside (after stroke margin)
  double min_stroke_margin_m = 0;
  bool stroke_ok = false;
  std::array<double, kLegCount> base_cone_rad{};       // joint angles
  std::array<double, kLegCount> platform_cone_rad{};
  double min_cone_margin_rad = 0;                      // min over all 12 joints of max - angle
  bool cones_ok = false;
  double min_clearance_m = 0;     // smallest gap between leg surfaces minus required gap
  std::array<int, 2> closest_legs{0, 0};
  bool clearance_ok = false;
  double condition_number = 0;
  bool condition_ok = false;
  bool reachable = false;         // all of the above
  bool condition_checked = true;  // false for CheckLevel::kFast (conditioning not evaluated)
};

/// kFull: every test of check(); kFast: all but the condition number (per-cycle use).
enum class CheckLevel : std::uint8_t { kFull = 0, kFast };

class Stewart {
 public:
  explicit Stewart(const PlatformConfig& cfg);

  const PlatformConfig& config() const noexcept { return cfg_; }

  /// Closed-form IK. Non-finite pose → non-finite lengths (check() reports it unreachable).
  LegLengths inverse(const PlatformPose& q) const noexcept;
  /// Leg unit vectors u_i (in F) and lengths at q.
  LegLengths inverse(const PlatformPose& q, std::array<Eigen::Vector3d, kLegCount>& u_F) const noexcept;

  /// J at q: l̇ = J·(v_FP_F; w_FP_F), rows [u_iᵀ, ((R a_i) × u_i)ᵀ].
  Matrix6d jacobian(const PlatformPose& q) const noexcept;
  /// Leg rates (m/s) from pose rates: (ẋ, ẏ, ż) m/s and Euler rates (roll̇, pitcḣ, yaẇ) rad/s.
  LegLengths leg_rates(const PlatformPose& q, const PlatformPose& q_rate) const noexcept;
  /// Leg rates from a twist in F.
  LegLengths leg_rates_twist(const PlatformPose& q, const Eigen::Vector3d& v_FP_F,
                             const Eigen::Vector3d& w_FP_F) const noexcept;

  /// κ of J·diag(1,1,1,1/L,1/L,1/L); +inf if singular or q not finite.
  double condition_number(const PlatformPose& q) const noexcept;

  /// Forward kinematics from `guess` (normally the previous pose).
  FkResult forward(const LegLengths& legs, const PlatformPose& guess,
                   const FkOptions& opt = {}) const noexcept;

  /// Stroke, cones, leg-leg clearance and conditioning at q.
  WorkspaceCheck check(const PlatformPose& q) const noexcept;
  /// The same at the given level (kFull is check(q)).
  WorkspaceCheck check(const PlatformPose& q, CheckLevel level) const noexcept;
  /// IK and the check from one computation of R and the legs: returns inverse(q), fills *w
  /// (w.legs_m equals the returned lengths).
  LegLengths inverse_and_check(const PlatformPose& q, WorkspaceCheck& w,
                               CheckLevel level = CheckLevel::kFast) const noexcept;

  /// Legs at the home pose (all q = 0).
  const LegLengths& home_legs() const noexcept { return home_legs_; }

 private:
  PlatformConfig cfg_;
  LegLengths home_legs_{};
};

}  // namespace wavecue::kinematics
