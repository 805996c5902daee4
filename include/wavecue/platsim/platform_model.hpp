#pragma once
// PlatformModel: a Simbody multibody model of the Stewart platform, driven by the legs' positions,
// giving the platform pose and accelerations it really makes and each actuator's force.
// Simbody-free header (Eigen + wavecue types); Simbody lives in src/platsim/simbody_stewart.cpp
// (C++17, Simbody 3.7's headers do not compile as C++20).
//
// MODEL  Ground = base frame F (FRD, gravity g along +z). Bodies: the platform P (moving frame +
// payload, one rigid body, Free mobilizer); per leg a cylinder on a Universal joint at b_i (its z
// axis = the leg, zero angles = the leg's home direction; the universal has no spin about the leg)
// and a rod on a Slider along it, the slider coordinate being the joint-to-joint length l_i.
// Each loop is closed by a ball constraint between the rod's tip and the platform station a_i.
// Mobilities 6 + 6·(2+1) = 24, holonomic constraint equations 6·3 = 18: 6 dof, which the six
// prescribed sliders take. So the motion is fully kinematic — the platform pose is the forward
// kinematics of the legs, found by Simbody's constraint projection, not by wavecue's FK — and the
// dynamics only decide the forces.
//
// DRIVE  Prescribed motion (Motion::Custom, position level) on the sliders, not a PD servo: the
// drives are position servos whose setpoint the controller emits, the certification replay takes
// them as ideal (actual = command), and a prescribed motion gives the force needed to make exactly
// that motion as the Lagrange multiplier of the prescription — no servo gain, no servo lag in the
// forces, no stiff dynamics forcing a sub-millisecond step. Within a step each leg follows the
// quintic Hermite joining (l, l̇, l̈) at the step's start to the target (l, l̇, l̈) at its end (C2
// across steps, so the integrator never sees a jump in the prescribed acceleration).
//
// OUTPUT per step (Simbody's solution, at the step's end time):
//   pose            p_FP_F, R_FP of the platform body → PlatformPose (displacement from home)
//   v, w, a, alpha  of P's origin, in F
//   f_S_P           specific force a_S − g at the sensor station S (config sensor_P_m), in P.
//                   At rest f_S_P = (0, 0, −g)
//   force_N[i]      the actuator's axial force: the mobility force Simbody needs on slider i to
//                   follow the prescription (findMotionForces). POSITIVE PUSHES (extends the leg,
//                   pushes the platform away from the base; the static load is positive).
//   loop_error_m    largest distance between a rod tip and its platform station (constraint error)
//
// MATHS (what Simbody solves, for reference): with q the 24 coordinates, M(q) u̇ + Gᵀλ + Pᵀτ =
// f_applied − c(q,u), G u̇ = b (loop closure, twice differentiated), P u̇ = l̈(t) (prescription);
// λ are the ball-joint reaction multipliers, τ the prescribed-motion multipliers; force_N = −τ
// in Simbody's sign (the force the mobilizer must apply along +q). For massless legs this reduces
// to the platform's Newton–Euler equations Jᵀ f = [m(a_C − g); I_C α + ω×I_C ω + c×m(a_C − g)]
// (moments about P's origin, c = R c_P) with J the kinematics Jacobian — the tests check it.
//
// NOT REAL-TIME: Simbody allocates in every step (measured 1,500–2,300 heap blocks, ~0.7 ms CPU;
// docs/platsim.md). For offline
// certification replays and tests only; never call it from the 1 kHz loop.

#include <array>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <vector>

#include <Eigen/Core>

#include "wavecue/core/types.hpp"
#include "wavecue/kinematics/platform_config.hpp"
#include "wavecue/kinematics/stewart.hpp"
#include "wavecue/platsim/dynamics_config.hpp"

namespace wavecue::platsim {

namespace detail {
class SimbodyStewart;
}

/// Leg position, velocity, acceleration at one instant (each leg).
struct LegMotion {
  LegLengths l_m{};
  LegLengths v_m_s{};
  LegLengths a_m_s2{};
};

struct PlatsimSample {
  double t_s = 0;
  PlatformPose pose{};                          // displacement from home (kinematics convention)
  Eigen::Vector3d p_FP_F = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_FP = Eigen::Matrix3d::Identity();
  Eigen::Vector3d v_FP_F = Eigen::Vector3d::Zero(), w_FP_F = Eigen::Vector3d::Zero();
  Eigen::Vector3d a_FP_F = Eigen::Vector3d::Zero(), alpha_FP_F = Eigen::Vector3d::Zero();
  Eigen::Vector3d f_S_P = Eigen::Vector3d::Zero();  // specific force at the sensor point, in P
  std::array<double, kLegCount> force_N{};      // actuator axial force, + pushes (extends)
  LegLengths legs_m{};                          // slider coordinates (as prescribed)
  double loop_error_m = 0;                      // largest ball-joint separation
  // The model's pose against wavecue's FK of the same legs (Stewart::forward from the previous
  // pose): position and rotation-angle differences. NaN if FK did not converge.
  double fk_error_m = 0, fk_error_rad = 0;
  bool ok = false;                              // finite, step completed at the requested time
};

class PlatformModel {
 public:
  PlatformModel(const kinematics::PlatformConfig& platform, const DynamicsConfig& dynamics);
  ~PlatformModel();
  PlatformModel(const PlatformModel&) = delete;
  PlatformModel& operator=(const PlatformModel&) = delete;

  /// Starts at time t0 with the legs at `legs` (their velocity and acceleration too; zero = at
  /// rest). The platform is assembled by Simbody's projection from the pose `guess` (home by
  /// default; wavecue's FK is not used). Returns the first sample.
  const PlatsimSample& reset(const LegMotion& legs, double t0_s = 0.0,
                             const PlatformPose& guess = {});
  /// Integrates to t_s (> current time) with the legs reaching `target` there. A step Simbody
  /// cannot complete (NaN target, singular pose) returns ok = false, is counted in failures(),
  /// and the model is re-assembled at the target from the last good pose, so the next good
  /// target recovers.
  const PlatsimSample& step_to(double t_s, const LegMotion& target);
  const PlatsimSample& sample() const noexcept { return out_; }
  long integrator_steps() const;
  /// Steps Simbody did not complete (the model is then re-assembled at the target; counted).
  long failures() const noexcept { return failures_; }

  const DynamicsConfig& dynamics() const noexcept { return dyn_; }

 private:
  void convert(bool ok);
  kinematics::PlatformConfig pf_;
  kinematics::Stewart kin_;
  DynamicsConfig dyn_;
  LegMotion last_{};
  PlatformPose last_good_pose_{};  // re-assembly guess after a failed step
  long failures_ = 0;
  std::unique_ptr<detail::SimbodyStewart> sim_;
  PlatsimSample out_{};
};

/// Per-leg force figures of a replay (certification).
struct ForceSummary {
  std::array<double, kLegCount> max_abs_N{};    // max |force| per leg
  std::array<double, kLegCount> min_N{}, max_N{};
  std::array<double, kLegCount> t_of_max_abs_s{};
  double peak_abs_N = 0;                        // max over legs
  int peak_leg = 0;
  double limit_N = 0;
  std::uint64_t samples_over_limit = 0;         // sample-leg pairs with |force| > limit
  double max_loop_error_m = 0;
  double max_pose_error_m = 0;                  // |p_FP(model) − p_FP(FK of the legs)|, if checked
  double max_pose_error_rad = 0;
  std::uint64_t failed_steps = 0;               // steps Simbody did not complete (counted, skipped)
  std::uint64_t samples = 0;
  bool pass() const { return samples_over_limit == 0 && failed_steps == 0; }
};

/// Replays leg-length samples taken every `period_s` (the controller's emitted setpoints) through
/// the model: velocities and accelerations by central differences (the second difference is the
/// acceleration the safety monitor measures), one model step per sample. `on_sample(k, s)` is
/// called for every sample if given. Throws std::runtime_error if fewer than 3 samples.
template <class F>
ForceSummary replay_legs(PlatformModel& model, const std::vector<LegLengths>& legs, double period_s,
                         F&& on_sample);
ForceSummary replay_legs(PlatformModel& model, const std::vector<LegLengths>& legs, double period_s);

/// Central-difference leg motion at sample k of a uniformly sampled sequence (ends: one-sided,
/// zero acceleration at the ends).
LegMotion leg_motion_at(const std::vector<LegLengths>& legs, std::size_t k, double period_s) noexcept;

// ---- template implementation ----
namespace detail {
void accumulate(ForceSummary& s, const PlatsimSample& x, double limit_N) noexcept;
}

template <class F>
ForceSummary replay_legs(PlatformModel& model, const std::vector<LegLengths>& legs, double period_s,
                         F&& on_sample) {
  ForceSummary sum;
  sum.limit_N = model.dynamics().force_limit_N;
  if (legs.size() < 3) throw std::runtime_error("platsim replay: fewer than 3 leg samples");
  const PlatsimSample* s = &model.reset(leg_motion_at(legs, 0, period_s), 0.0);
  detail::accumulate(sum, *s, sum.limit_N);
  on_sample(std::size_t{0}, *s);
  for (std::size_t k = 1; k < legs.size(); ++k) {
    s = &model.step_to(static_cast<double>(k) * period_s, leg_motion_at(legs, k, period_s));
    detail::accumulate(sum, *s, sum.limit_N);
    on_sample(k, *s);
  }
  return sum;
}

}  // namespace wavecue::platsim
