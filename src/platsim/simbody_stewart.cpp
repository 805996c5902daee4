// The Simbody model of the Stewart platform (simbody_stewart.hpp). Built as C++17.
//
// Tree (Simbody mobilizers):  Ground (= F, gravity along +z)
//   ├─ platform P    MobilizedBody::Free          6 dof, platform frame + payload mass
//   └─ for each leg i:
//        cylinder    MobilizedBody::Universal     at b_i; frame z = leg axis (home direction at q = 0)
//        rod         MobilizedBody::Slider        on the cylinder along its z; q = joint-to-joint length
// Loop closure: Constraint::Ball(platform station a_i, rod origin) for each leg (3 equations).
// Mobilities 6 + 6·3 = 24, constraints 18: 6 dof, all six taken by the prescribed sliders
// (Motion::Custom, position level), so the motion is fully kinematic and the prescribed-motion
// multipliers are the actuator forces. Simbody integrates the dependent q (platform, universals)
// and projects them onto the constraint manifold; it computes the accelerations and multipliers.
#include "simbody_stewart.hpp"

#include <Simbody.h>

#include <algorithm>
#include <cmath>
#include <exception>

namespace wavecue::platsim::detail {
namespace {

using namespace SimTK;

Vec3 v3(const V3& a) { return Vec3(a[0], a[1], a[2]); }

MassProperties mass_props(const MassProps& m) {
  const Inertia I(Vec3(m.inertia_origin[0], m.inertia_origin[1], m.inertia_origin[2]),
                  Vec3(m.inertia_origin[3], m.inertia_origin[4], m.inertia_origin[5]));
  return MassProperties(m.mass_kg, v3(m.com_m), I);
}

// Quintic Hermite segment for the six legs: position, velocity and acceleration at both ends.
struct Segment {
  double t0 = 0, t1 = 1;
  double c[6][6] = {};  // per leg: l(t0 + tau) = sum_k c[i][k] tau^k
  void set(double ta, const LegKnot& k0, double tb, const LegKnot& k1) {
    t0 = ta;
    t1 = tb;
    const double h = tb - ta, h2 = h * h, h3 = h2 * h, h4 = h3 * h, h5 = h4 * h;
    for (int i = 0; i < 6; ++i) {
      const double p0 = k0.l[i], v0 = k0.v[i], a0 = k0.a[i];
      const double d = k1.l[i] - p0, v1 = k1.v[i], a1 = k1.a[i];
      c[i][0] = p0;
      c[i][1] = v0;
      c[i][2] = 0.5 * a0;
      c[i][3] = (20 * d - (8 * v1 + 12 * v0) * h - (3 * a0 - a1) * h2) / (2 * h3);
      c[i][4] = (-30 * d + (14 * v1 + 16 * v0) * h + (3 * a0 - 2 * a1) * h2) / (2 * h4);
      c[i][5] = (12 * d - 6 * (v1 + v0) * h + (a1 - a0) * h2) / (2 * h5);
    }
  }
  void eval(int i, double t, double& p, double& v, double& a) const {
    const double x = t - t0;
    const double* k = c[i];
    p = k[0] + x * (k[1] + x * (k[2] + x * (k[3] + x * (k[4] + x * k[5]))));
    v = k[1] + x * (2 * k[2] + x * (3 * k[3] + x * (4 * k[4] + x * 5 * k[5])));
    a = 2 * k[2] + x * (6 * k[3] + x * (12 * k[4] + x * 20 * k[5]));
  }
};

// Prescribes slider i from the shared segment (the segment is replaced between steps only).
class LegMotion : public Motion::Custom::Implementation {
 public:
  LegMotion(const Segment* seg, int leg) : seg_(seg), leg_(leg) {}
  Motion::Level getLevel(const State&) const override { return Motion::Position; }
  void calcPrescribedPosition(const State& s, int nq, Real* q) const override {
    double p, v, a;
    seg_->eval(leg_, s.getTime(), p, v, a);
    if (nq == 1) q[0] = p;
  }
  void calcPrescribedPositionDot(const State& s, int nq, Real* qd) const override {
    double p, v, a;
    seg_->eval(leg_, s.getTime(), p, v, a);
    if (nq == 1) qd[0] = v;
  }
  void calcPrescribedPositionDotDot(const State& s, int nq, Real* qdd) const override {
    double p, v, a;
    seg_->eval(leg_, s.getTime(), p, v, a);
    if (nq == 1) qdd[0] = a;
  }

 private:
  const Segment* seg_;
  int leg_;
};

}  // namespace

struct SimbodyStewart::Impl {
  ModelSpec spec;
  MultibodySystem system;
  SimbodyMatterSubsystem matter{system};
  GeneralForceSubsystem forces{system};
  MobilizedBody::Free platform;
  std::array<MobilizedBody::Universal, 6> cyl;
  std::array<MobilizedBody::Slider, 6> rod;
  std::array<Rotation, 6> R_G_joint;  // universal inboard frame orientation in Ground
  Segment seg;
  LegKnot last{};
  std::unique_ptr<Integrator> integ;
  RawSample out;
  Vector mobility_forces;
  long steps = 0;

  void fill_sample(const State& s) {
    system.realize(s, Stage::Acceleration);
    out.t_s = s.getTime();
    const Transform& X = platform.getBodyTransform(s);
    for (int r = 0; r < 3; ++r) {
      out.p_FP_F[r] = X.p()[r];
      for (int c = 0; c < 3; ++c) out.R_FP[3 * r + c] = X.R()[r][c];
    }
    const SpatialVec& V = platform.getBodyVelocity(s);
    const SpatialVec& A = platform.getBodyAcceleration(s);
    const Vec3 aS = platform.findStationAccelerationInGround(s, v3(spec.sensor_P_m));
    for (int r = 0; r < 3; ++r) {
      out.w_FP_F[r] = V[0][r];
      out.v_FP_F[r] = V[1][r];
      out.alpha_FP_F[r] = A[0][r];
      out.a_FP_F[r] = A[1][r];
      out.a_FS_F[r] = aS[r];
    }
    matter.findMotionForces(s, mobility_forces);
    double err = 0;
    for (int i = 0; i < 6; ++i) {
      // Simbody reports tau of M u̇ + Pᵀτ = f (the constraint side): the actuator applies −τ.
      out.force_N[i] = -mobility_forces[rod[i].getFirstUIndex(s)];
      out.leg_m[i] = rod[i].getOneQ(s, 0);
      const Vec3 d = platform.findStationLocationInGround(s, v3(spec.a_P[i])) -
                     rod[i].getBodyOriginLocation(s);
      err = std::max(err, d.norm());
    }
    out.loop_error_m = err;
    out.ok = std::isfinite(err) && std::isfinite(out.force_N[0]);
  }
};

SimbodyStewart::SimbodyStewart(const ModelSpec& spec) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.spec = spec;
  Force::Gravity(m.forces, m.matter, UnitVec3(0, 0, 1), spec.gravity_m_s2);
  Body::Rigid pbody(mass_props(spec.platform));
  m.platform = MobilizedBody::Free(m.matter.Ground(), Transform(), pbody, Transform());
  // Slider translates along x of its frames: turn x onto the leg axis z.
  const Rotation x_to_z(-Pi / 2, YAxis);
  for (int i = 0; i < 6; ++i) {
    m.R_G_joint[i] = Rotation(UnitVec3(v3(spec.home_axis_F[i])), ZAxis);
    Body::Rigid cbody(mass_props(spec.cylinder));
    m.cyl[i] = MobilizedBody::Universal(m.matter.Ground(), Transform(m.R_G_joint[i], v3(spec.b_F[i])),
                                        cbody, Transform());
    Body::Rigid rbody(mass_props(spec.rod));
    m.rod[i] = MobilizedBody::Slider(m.cyl[i], Transform(x_to_z, Vec3(0)), rbody,
                                     Transform(x_to_z, Vec3(0)));
    Constraint::Ball(m.platform, v3(spec.a_P[i]), m.rod[i], Vec3(0));
    Motion::Custom(m.rod[i], new LegMotion(&m.seg, i));
  }
  m.system.realizeTopology();
  switch (spec.integrator) {
    case IntegratorKind::kRungeKutta3: m.integ = std::make_unique<RungeKutta3Integrator>(m.system); break;
    case IntegratorKind::kSemiExplicitEuler2:
      m.integ = std::make_unique<SemiExplicitEuler2Integrator>(m.system);
      break;
    default: m.integ = std::make_unique<RungeKuttaMersonIntegrator>(m.system); break;
  }
  m.integ->setAccuracy(spec.accuracy);
  m.integ->setConstraintTolerance(spec.constraint_tol);
  m.integ->setAllowInterpolation(false);  // end every step exactly on the knot
  m.integ->setMaximumStepSize(spec.max_step_s);
  if (spec.integrator == IntegratorKind::kSemiExplicitEuler2) m.integ->setFixedStepSize(spec.max_step_s);
  // Project only when the constraint error exceeds the tolerance (Simbody always does then):
  // projecting every step cost ~15 % more for no gain in the loop error (bench).
  m.integ->setProjectEveryStep(false);
}

SimbodyStewart::~SimbodyStewart() = default;

const RawSample& SimbodyStewart::reset(double t0, const LegKnot& k, const V3& p,
                                       const std::array<double, 4>& q) {
  Impl& m = *impl_;
  m.seg.set(t0, k, t0 + 1.0, k);
  m.last = k;
  State s = m.system.getDefaultState();
  s.setTime(t0);
  const Rotation R(Quaternion(q[0], q[1], q[2], q[3]));
  m.platform.setQToFitTransform(s, Transform(R, v3(p)));
  for (int i = 0; i < 6; ++i) {
    // Universal: R_FM = Rx(q0)·Ry(q1), so M's z (the leg) is (sin q1, -sin q0 cos q1, cos q0 cos q1)
    // in the joint's inboard frame.
    const Vec3 s_G = v3(p) + R * v3(m.spec.a_P[i]) - v3(m.spec.b_F[i]);
    const Vec3 d = ~m.R_G_joint[i] * s_G.normalize();
    m.cyl[i].setOneQ(s, 0, std::atan2(-d[1], d[2]));
    m.cyl[i].setOneQ(s, 1, std::asin(std::clamp(d[0], -1.0, 1.0)));
    m.rod[i].setOneQ(s, 0, k.l[i]);
  }
  try {
    m.system.realize(s, Stage::Time);
    m.system.project(s, 1e-12);
    m.integ->initialize(s);
    m.fill_sample(m.integ->getState());
  } catch (const std::exception&) {
    m.out.ok = false;
  }
  return m.out;
}

const RawSample& SimbodyStewart::step_to(double t1, const LegKnot& k) {
  Impl& m = *impl_;
  const double t0 = m.integ->getTime();
  m.out.ok = false;
  if (!(t1 > t0)) return m.out;
  m.seg.set(t0, m.last, t1, k);
  m.last = k;
  // The segment changed: the integrator's cached derivatives at t0 are still right (the new
  // segment starts from the old one's end values), so no reinitialisation is needed.
  try {
    for (int guard = 0; guard < 1000 && m.integ->getTime() < t1; ++guard) {
      const Integrator::SuccessfulStepStatus st = m.integ->stepTo(t1);
      ++m.steps;
      if (st == Integrator::EndOfSimulation) break;
    }
    m.fill_sample(m.integ->getState());
  } catch (const std::exception&) {  // Simbody throws when a step fails (singular, no progress)
    m.out.ok = false;
    return m.out;
  }
  if (std::fabs(m.integ->getTime() - t1) > 1e-12) m.out.ok = false;
  return m.out;
}

const RawSample& SimbodyStewart::sample() const { return impl_->out; }
long SimbodyStewart::steps_taken() const { return impl_->steps; }

}  // namespace wavecue::platsim::detail
