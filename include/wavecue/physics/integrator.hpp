#pragma once
// Fixed-step 6-DoF rigid-body integrator for the real-time path (allocation-free, Eigen
// fixed-size types only).
//
// State: CoM position p (W), CoM velocity v (W), attitude q_WB (unit quaternion), body rate
// w (B), engine speed w_e. One force evaluation per step gives F (W, weight included), the
// moment M about the CoM (B) and dw_e. Semi-implicit (symplectic) Euler:
//   v'   = v + dt F/m
//   w'   = w + dt I^-1 (M - w x I w)           (Euler's equations in B)
//   p'   = p + dt v'
//   q'   = normalize(q * exp(dt w' / 2))       (exact rotation by w' dt, renormalised)
//   w_e' = max(0, w_e + dt dw_e)
// Why this one: one force evaluation per step (the force loop is the cost: RK4 would be 4x);
// symplectic, so a conservative system (buoyancy + weight, no drag) keeps a bounded energy
// error instead of drifting (tests: energy bounded); first order, but at 1 ms the error over a
// 10 s manoeuvre stays within the tolerances of tests/physics/model (Simbody, RK-Merson at
// 1e-9, as the reference). Stability: the stiffest force (heave stiffness rho g A_wp / m,
// ~40 rad^2/s^2, and the quadratic drag rates, < 100 /s) is far inside |lambda dt| < 2.

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "wavecue/physics/forces.hpp"

namespace wavecue::physics {

inline void semi_implicit_euler_step(RigidState& x, const ForceResult& f, double mass,
                                     const Eigen::Matrix3d& I_B, const Eigen::Matrix3d& I_B_inv,
                                     double dt) noexcept {
  x.v_WC_W += (dt / mass) * f.F_W;
  const Eigen::Vector3d w = x.w_WB_B;
  x.w_WB_B = w + dt * (I_B_inv * (f.M_B - w.cross(I_B * w)));
  x.p_WC += dt * x.v_WC_W;
  const Eigen::Vector3d th = dt * x.w_WB_B;
  const double ang = th.norm();
  Eigen::Quaterniond dq;
  if (ang > 1e-12) {
    dq = Eigen::Quaterniond(Eigen::AngleAxisd(ang, th / ang));
  } else {
    dq = Eigen::Quaterniond(1.0, 0.5 * th.x(), 0.5 * th.y(), 0.5 * th.z());
  }
  x.q_WB = (x.q_WB * dq).normalized();
  x.engine_rad_s = std::max(0.0, x.engine_rad_s + dt * f.engine_accel_rad_s2);
}

}  // namespace wavecue::physics
