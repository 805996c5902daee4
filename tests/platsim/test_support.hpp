#pragma once
// Shared helpers of the platsim tests: configs, an analytic pose trajectory with its exact
// derivatives, the legs' exact motion along it and the massless-leg inverse dynamics.
#include <cmath>

#include <Eigen/Geometry>

#include "wavecue/kinematics/platform_config.hpp"
#include "wavecue/kinematics/stewart.hpp"
#include "wavecue/platsim/dynamics_config.hpp"
#include "wavecue/platsim/platform_model.hpp"

namespace wavecue::platsim::testing {

inline kinematics::PlatformConfig platform() {
  return kinematics::load_platform_config(kinematics::default_platform_config_path());
}
inline DynamicsConfig dynamics() { return load_dynamics_config(default_dynamics_config_path()); }
/// The shipped dynamics with ~massless legs (1e-6 kg: Simbody needs terminal bodies with mass).
inline DynamicsConfig massless_legs() {
  DynamicsConfig d = dynamics();
  for (LegBody* b : {&d.cylinder, &d.rod}) {
    b->mass_kg = 1e-6;
    b->axial_inertia_kg_m2 = 1e-9;
    b->transverse_inertia_kg_m2 = 1e-9;
  }
  return d;
}

/// Rigid motion of P: position p_FP_F and rotation R_FP with first and second derivatives.
struct Kin {
  Eigen::Vector3d p, v, a;        // P's origin in F
  Eigen::Matrix3d R;
  Eigen::Vector3d w, alpha;       // angular velocity / acceleration in F
  PlatformPose pose;
};

/// Surge, heave and pitch sines (pitch about y only, so w = (0, theta', 0) exactly).
struct SineTrajectory {
  double h = 0.56;
  double ax = 0.05, fx = 0.7;      // surge m, Hz
  double az = 0.04, fz = 1.1, phz = 0.3;  // heave
  double at = 0.20, ft = 0.5;      // pitch rad (11.5 deg)
  Kin at_time(double t) const {
    const double wx = 2 * M_PI * fx, wz = 2 * M_PI * fz, wt = 2 * M_PI * ft;
    Kin k;
    const double x = ax * std::sin(wx * t), z = az * std::sin(wz * t + phz), th = at * std::sin(wt * t);
    k.pose = {x, 0, z, 0, th, 0};
    k.p = {x, 0, z - h};
    k.v = {ax * wx * std::cos(wx * t), 0, az * wz * std::cos(wz * t + phz)};
    k.a = {-ax * wx * wx * std::sin(wx * t), 0, -az * wz * wz * std::sin(wz * t + phz)};
    k.R = Eigen::AngleAxisd(th, Eigen::Vector3d::UnitY()).toRotationMatrix();
    k.w = {0, at * wt * std::cos(wt * t), 0};
    k.alpha = {0, -at * wt * wt * std::sin(wt * t), 0};
    return k;
  }
};

/// Exact leg length, rate and acceleration for a rigid motion.
inline LegMotion legs_of(const kinematics::PlatformConfig& pf, const Kin& k) {
  LegMotion m;
  for (int i = 0; i < kLegCount; ++i) {
    const Eigen::Vector3d r = k.R * pf.a_P[i];
    const Eigen::Vector3d s = k.p + r - pf.b_F[i];
    const Eigen::Vector3d v = k.v + k.w.cross(r);
    const Eigen::Vector3d a = k.a + k.alpha.cross(r) + k.w.cross(k.w.cross(r));
    const double l = s.norm(), ld = s.dot(v) / l;
    m.l_m[i] = l;
    m.v_m_s[i] = ld;
    m.a_m_s2[i] = (v.dot(v) + s.dot(a) - ld * ld) / l;
  }
  return m;
}

/// Massless-leg inverse dynamics: solves Jᵀ f = [m(a_C − g); I_C α + ω×I_C ω + c×m(a_C − g)]
/// (moments about P's origin, c = R c_P, J rows [u_iᵀ, ((R a_i)×u_i)ᵀ], f > 0 pushes).
inline std::array<double, 6> inverse_dynamics(const kinematics::Stewart& kin, const DynamicsConfig& d,
                                              const Kin& k) {
  const RigidMass mo = d.moving_about_origin();
  const double m = mo.mass_kg;
  const Eigen::Vector3d cP = mo.com_P_m;
  const Eigen::Matrix3d IC_P = mo.inertia_kg_m2 - m * (cP.squaredNorm() * Eigen::Matrix3d::Identity() - cP * cP.transpose());
  const Eigen::Vector3d c = k.R * cP;
  const Eigen::Vector3d aC = k.a + k.alpha.cross(c) + k.w.cross(k.w.cross(c));
  const Eigen::Vector3d g(0, 0, d.gravity_m_s2);
  const Eigen::Vector3d F = m * (aC - g);
  const Eigen::Matrix3d IC = k.R * IC_P * k.R.transpose();
  const Eigen::Vector3d M = IC * k.alpha + k.w.cross(IC * k.w) + c.cross(F);
  const kinematics::Matrix6d J = kin.jacobian(k.pose);  // the kinematics' own Jacobian
  Eigen::Matrix<double, 6, 1> w;
  w << F, M;
  const Eigen::Matrix<double, 6, 1> f = J.transpose().fullPivLu().solve(w);
  std::array<double, 6> out{};
  for (int i = 0; i < 6; ++i) out[i] = f[i];
  return out;
}

}  // namespace wavecue::platsim::testing
