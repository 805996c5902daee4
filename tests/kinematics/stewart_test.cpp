// Stewart kinematics against first principles: closed-form IK, finite differences, FK round
// trips over the whole Table 1 box, failure reporting, workspace flags, zero allocations.
#include "wavecue/kinematics/stewart.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include "alloc_counter.hpp"
#include "wavecue/kinematics/platform_config.hpp"

namespace {

using namespace wavecue;
using namespace wavecue::kinematics;

const PlatformConfig& default_cfg() {
  static const PlatformConfig c = load_platform_config(default_platform_config_path());
  return c;
}

PlatformPose pose_deg(double x, double y, double z, double r, double p, double yw) {
  return {x, y, z, deg_to_rad(r), deg_to_rad(p), deg_to_rad(yw)};
}

double max_leg_diff(const LegLengths& a, const LegLengths& b) {
  double m = 0;
  for (int i = 0; i < kLegCount; ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

// Pose distance: position (m) and rotation angle between the two attitudes (rad).
std::pair<double, double> pose_error(const PlatformPose& a, const PlatformPose& b) {
  const double dp = std::hypot(a.x_m - b.x_m, a.y_m - b.y_m, a.z_m - b.z_m);
  const Eigen::AngleAxisd d(rotation_of(a).transpose() * rotation_of(b));
  return {dp, std::abs(d.angle())};
}

TEST(Stewart, RotationMatchesZyxAndRoundTripsEuler) {
  const PlatformPose q = pose_deg(0, 0, 0, 20, -15, 30);
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(q.yaw_rad, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(q.pitch_rad, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(q.roll_rad, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  EXPECT_LT((rotation_of(q) - R).norm(), 1e-15);
  const Eigen::Vector3d rpy = rpy_of(R);
  EXPECT_NEAR(rpy.x(), q.roll_rad, 1e-14);
  EXPECT_NEAR(rpy.y(), q.pitch_rad, 1e-14);
  EXPECT_NEAR(rpy.z(), q.yaw_rad, 1e-14);
  // Positive pitch lifts the front (x > 0) of the platform: z becomes more negative (up).
  const Eigen::Vector3d front = rotation_of(pose_deg(0, 0, 0, 0, 10, 0)) * Eigen::Vector3d(1, 0, 0);
  EXPECT_LT(front.z(), 0.0);
}

TEST(Stewart, PureHeaveGivesSixEqualLegsOfTheClosedFormLength) {
  const Stewart st(default_cfg());
  const auto& c = default_cfg();
  for (double z : {-0.085, -0.04, 0.0, 0.03, 0.085, 0.12}) {
    const LegLengths l = st.inverse(PlatformPose{0, 0, z, 0, 0, 0});
    // Horizontal offset of every leg is the same by symmetry; vertical is h - z.
    const Eigen::Vector3d s0 = c.a_P[0] - c.b_F[0];
    const double expect = std::hypot(s0.head<2>().norm(), c.home_height_m - z);
    for (int i = 0; i < kLegCount; ++i) EXPECT_NEAR(l[i], expect, 1e-12) << "z " << z << " leg " << i;
  }
}

TEST(Stewart, JacobianMatchesFiniteDifferencesOfTheTwist) {
  const Stewart st(default_cfg());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  const double h = 1e-6;
  for (int k = 0; k < 50; ++k) {
    const PlatformPose q = pose_deg(0.08 * u(rng), 0.08 * u(rng), 0.08 * u(rng), 25 * u(rng),
                                    25 * u(rng), 30 * u(rng));
    const Matrix6d J = st.jacobian(q);
    for (int c = 0; c < 6; ++c) {
      // Move along twist component c: translation in F, or rotation about F's axis.
      auto moved = [&](double e) {
        Eigen::Vector3d p(q.x_m, q.y_m, q.z_m);
        Eigen::Matrix3d R = rotation_of(q);
        if (c < 3) p[c] += e;
        else R = Eigen::AngleAxisd(e, Eigen::Vector3d::Unit(c - 3)).toRotationMatrix() * R;
        const Eigen::Vector3d rpy = rpy_of(R);
        return st.inverse(PlatformPose{p.x(), p.y(), p.z(), rpy.x(), rpy.y(), rpy.z()});
      };
      const LegLengths lp = moved(h), lm = moved(-h);
      for (int i = 0; i < kLegCount; ++i)
        EXPECT_NEAR(J(i, c), (lp[i] - lm[i]) / (2 * h), 1e-8) << "row " << i << " col " << c;
    }
  }
}

TEST(Stewart, LegRatesFromEulerRatesMatchFiniteDifferences) {
  const Stewart st(default_cfg());
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  const double dt = 1e-6;
  for (int k = 0; k < 50; ++k) {
    const PlatformPose q = pose_deg(0.08 * u(rng), 0.08 * u(rng), 0.08 * u(rng), 25 * u(rng),
                                    25 * u(rng), 30 * u(rng));
    const PlatformPose qd{0.3 * u(rng), 0.3 * u(rng), 0.3 * u(rng),
                          0.5 * u(rng), 0.5 * u(rng), 0.7 * u(rng)};
    auto at = [&](double t) {
      auto a = q.as_array();
      const auto b = qd.as_array();
      for (int i = 0; i < 6; ++i) a[i] += t * b[i];
      return st.inverse(PlatformPose::from_array(a));
    };
    const LegLengths rate = st.leg_rates(q, qd);
    const LegLengths lp = at(dt), lm = at(-dt);
    for (int i = 0; i < kLegCount; ++i)
      EXPECT_NEAR(rate[i], (lp[i] - lm[i]) / (2 * dt), 1e-8) << "leg " << i;
  }
}

// Dense grid over the Table 1 box (7 values per DoF: 117,649 poses): IK then FK from home
// must give back the pose to 1e-9 m / 1e-9 rad and the legs to 1e-9 m. The solver is tested
// on every pose of the box (assembly gate opened, since many corners are beyond the joint
// cones); with the default options every pose the workspace check accepts must converge.
TEST(Stewart, InverseForwardRoundTripOverTheTable1Box) {
  const Stewart st(default_cfg());
  const auto& L = default_cfg().limits.displacement;
  FkOptions open_gate;
  open_gate.cone_slack_rad = 3.2;
  constexpr int n = 7;
  int count = 0, reachable = 0, worst_it = 0;
  double worst_p = 0, worst_r = 0;
  std::array<int, 6> k{};
  for (int idx = 0; idx < n * n * n * n * n * n; ++idx) {
    int rest = idx;
    for (int d = 0; d < 6; ++d) {
      k[d] = rest % n;
      rest /= n;
    }
    std::array<double, 6> a{};
    for (int d = 0; d < 6; ++d) a[d] = L[d] * (2.0 * k[d] / (n - 1) - 1.0);
    const PlatformPose q = PlatformPose::from_array(a);
    const LegLengths legs = st.inverse(q);
    const FkResult r = st.forward(legs, PlatformPose{}, open_gate);
    ASSERT_TRUE(r.converged) << "pose index " << idx << " status " << to_string(r.status);
    const auto [ep, er] = pose_error(q, r.pose);
    worst_p = std::max(worst_p, ep);
    worst_r = std::max(worst_r, er);
    worst_it = std::max(worst_it, r.iterations);
    ASSERT_LT(max_leg_diff(st.inverse(r.pose), legs), 1e-9);
    if (st.check(q).reachable) {
      ++reachable;
      const FkResult d = st.forward(legs, PlatformPose{});
      ASSERT_TRUE(d.converged) << "reachable pose index " << idx;
      ASSERT_LT(pose_error(q, d.pose).first, 1e-9);
    }
    ++count;
  }
  EXPECT_LT(worst_p, 1e-9);
  EXPECT_LT(worst_r, 1e-9);
  EXPECT_LE(worst_it, 12);
  EXPECT_GT(reachable, 1000);
  std::printf("round trip: %d poses (%d reachable), worst %.3g m, %.3g rad, %d iterations\n",
              count, reachable, worst_p, worst_r, worst_it);
}

// Random poses inside the workspace (rejection sampled from the box), FK from home.
TEST(Stewart, InverseForwardRoundTripOnRandomReachablePoses) {
  const Stewart st(default_cfg());
  const auto& L = default_cfg().limits.displacement;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  int n = 0;
  for (int tries = 0; tries < 200000 && n < 20000; ++tries) {
    std::array<double, 6> a{};
    for (int d = 0; d < 6; ++d) a[d] = L[d] * u(rng);
    const PlatformPose q = PlatformPose::from_array(a);
    if (!st.check(q).reachable) continue;
    ++n;
    const FkResult r = st.forward(st.inverse(q), PlatformPose{});
    ASSERT_TRUE(r.converged);
    const auto [ep, er] = pose_error(q, r.pose);
    ASSERT_LT(ep, 1e-9);
    ASSERT_LT(er, 1e-9);
  }
  EXPECT_EQ(n, 20000);
}

TEST(Stewart, ForwardFromThePreviousPoseTracksAMotionInFewIterations) {
  const Stewart st(default_cfg());
  // (a) The benchmark's trajectory: every DoF at 28 % of its limit at once, 120 s at 1 kHz.
  // (b) A large combined motion (up to 0.07 m, 25 deg), 4 s at 1 kHz.
  for (int traj = 0; traj < 2; ++traj) {
    PlatformPose prev{};
    int worst = 0;
    const int steps = traj == 0 ? 120000 : 4000;
    for (int k = 0; k <= steps; ++k) {
      const double t = k * 1e-3;
      const double s = 0.28;
      const PlatformPose q =
          traj == 0
              ? PlatformPose{s * 0.085 * std::sin(2.0 * t), s * 0.085 * std::sin(3.1 * t),
                             s * 0.085 * std::sin(1.3 * t), s * deg_to_rad(25) * std::sin(2.3 * t),
                             s * deg_to_rad(25) * std::sin(1.7 * t),
                             s * deg_to_rad(30) * std::sin(0.9 * t)}
              : pose_deg(0.06 * std::sin(2 * t), 0.05 * std::sin(3 * t), 0.07 * std::sin(1.3 * t),
                         20 * std::sin(2.1 * t), 22 * std::sin(1.7 * t), 25 * std::sin(0.9 * t));
      if (traj == 0 && k % 10 == 0) {
        ASSERT_TRUE(st.check(q).reachable) << "t " << t;
      }
      const FkResult r = st.forward(st.inverse(q), prev);
      ASSERT_TRUE(r.converged) << "trajectory " << traj << " t " << t;
      ASSERT_LT(pose_error(q, r.pose).first, 1e-9);
      worst = std::max(worst, r.iterations);
      prev = r.pose;
    }
    EXPECT_LE(worst, 3) << "trajectory " << traj;
  }
}

// FK from a poor guess at 25 deg: either the true pose, or converged == false. Never a
// different pose reported as converged.
TEST(Stewart, ForwardFromPoorGuessesConvergesToTheTruthOrSaysItDidNot) {
  const Stewart st(default_cfg());
  // Reachable poses at 25 deg (combined with other axes where the workspace allows).
  const PlatformPose truths[] = {pose_deg(0.0, 0.0, 0.0, 25, 0, 0),
                                 pose_deg(0.0, 0.0, 0.03, 0, -25, 5),
                                 pose_deg(0.02, 0.0, 0.0, 0, -25, 0), pose_deg(0, 0, 0, 0, 0, 30)};
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (const PlatformPose& truth : truths) {
    ASSERT_TRUE(st.check(truth).reachable);
    const LegLengths legs = st.inverse(truth);
    int ok = 0, refused = 0;
    for (int k = 0; k < 400; ++k) {
      // The opposite 25 deg corner, then guesses up to 0.3 m and 60 deg per axis away.
      const PlatformPose g = k == 0 ? pose_deg(-0.085, 0.085, -0.085, -25, 25, -30)
                                    : pose_deg(0.3 * u(rng), 0.3 * u(rng), 0.3 * u(rng),
                                               60 * u(rng), 60 * u(rng), 60 * u(rng));
      const FkResult r = st.forward(legs, g);
      if (r.converged) {
        const auto [ep, er] = pose_error(truth, r.pose);
        EXPECT_LT(ep, 1e-9) << "guess " << k << " converged to a different pose";
        EXPECT_LT(er, 1e-9) << "guess " << k;
        EXPECT_LT(r.max_residual_m, 1e-9);
        ++ok;
      } else {
        EXPECT_NE(r.status, FkStatus::kConverged);
        ++refused;
      }
      if (k == 0) {
        EXPECT_TRUE(r.converged) << "from the opposite corner";
      }
    }
    EXPECT_GT(ok, 200);  // most such guesses do converge
    std::printf("poor guesses: %d converged to the truth, %d reported not converged\n", ok,
                refused);
  }
}

// The reason for the rotation step: genhexkins' update (angular Newton step added straight to
// roll-pitch-yaw) is not a Newton step away from zero attitude, so it converges only
// linearly there. Same J, same tolerance, no step clamp in either.
TEST(Stewart, RotationStepConvergesFasterThanAnEulerAngleStep) {
  const Stewart st(default_cfg());
  auto euler_fk = [&](const LegLengths& L, PlatformPose q) {
    for (int it = 0; it < 100; ++it) {
      const LegLengths l = st.inverse(q);
      Vector6d r;
      double m = 0;
      for (int i = 0; i < kLegCount; ++i) {
        r[i] = l[i] - L[i];
        m = std::max(m, std::abs(r[i]));
      }
      if (m < 1e-11) return it;
      const Vector6d d = Eigen::FullPivLU<Matrix6d>(st.jacobian(q)).solve(-r);
      q.x_m += d[0], q.y_m += d[1], q.z_m += d[2];
      q.roll_rad += d[3], q.pitch_rad += d[4], q.yaw_rad += d[5];
    }
    return 100;
  };
  FkOptions unclamped;
  unclamped.max_step_m = 1e9;
  unclamped.max_step_rad = 1e9;
  unclamped.cone_slack_rad = 3.2;
  unclamped.max_iterations = 100;
  for (const PlatformPose& q : {pose_deg(0, 0, 0, 0, 25, 30), pose_deg(0, 0, 0, 20, 20, 20),
                                pose_deg(0.085, 0.085, 0.085, 25, 25, 30)}) {
    const LegLengths L = st.inverse(q);
    const int n_euler = euler_fk(L, PlatformPose{});
    const FkResult r = st.forward(L, PlatformPose{}, unclamped);
    ASSERT_TRUE(r.converged);
    EXPECT_LE(r.iterations, 7);
    EXPECT_GE(n_euler, 2 * r.iterations);
    std::printf("from home: rotation step %d iterations, Euler-angle step %d\n", r.iterations,
                n_euler);
  }
}

TEST(Stewart, ForwardReportsTheMirrorAssemblyAsWrongNotConverged) {
  const Stewart st(default_cfg());
  const double h = default_cfg().home_height_m;
  // All joints lie in z = 0 planes, so the platform reflected below the base has the same legs.
  const FkResult r = st.forward(st.home_legs(), PlatformPose{0, 0, 2 * h, 0, 0, 0});
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.status, FkStatus::kWrongAssembly);
}

TEST(Stewart, ForwardRefusesBadInputAndImpossibleLegs) {
  const Stewart st(default_cfg());
  LegLengths l = st.home_legs();
  l[3] = std::nan("");
  FkResult r = st.forward(l, PlatformPose{});
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.status, FkStatus::kBadInput);
  r = st.forward(st.home_legs(), PlatformPose{0, 0, 0, std::nan(""), 0, 0});
  EXPECT_EQ(r.status, FkStatus::kBadInput);
  // Legs no platform can have (one leg 3 m, the others 0.6 m): iteration cap, not converged.
  l = {3.0, 0.6, 0.6, 0.6, 0.6, 0.6};
  r = st.forward(l, PlatformPose{});
  EXPECT_FALSE(r.converged);
  EXPECT_GT(r.max_residual_m, 1e-3);
  EXPECT_LE(r.iterations, FkOptions{}.max_iterations);
  // A hard cap of 1 iteration from far away is honoured and reported.
  FkOptions one;
  one.max_iterations = 1;
  r = st.forward(st.inverse(pose_deg(0, 0, 0, 25, 25, 30)), PlatformPose{}, one);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.status, FkStatus::kMaxIterations);
  EXPECT_EQ(r.iterations, 1);
}

TEST(Stewart, EveryTable1SingleAxisLimitIsReachableWithMargin) {
  const auto& c = default_cfg();
  const Stewart st(c);
  // Table 1 itself, not only what the file says.
  const DofArray table1{0.085, 0.085, 0.085, deg_to_rad(25), deg_to_rad(25), deg_to_rad(30)};
  for (int d = 0; d < 6; ++d) {
    EXPECT_GE(c.limits.displacement[d], table1[d] - 1e-12) << "dof " << d;
    for (double s : {-1.0, 1.0}) {
      std::array<double, 6> a{};
      a[d] = s * table1[d];
      const WorkspaceCheck w = st.check(PlatformPose::from_array(a));
      EXPECT_TRUE(w.reachable) << "dof " << d << " sign " << s;
      EXPECT_GT(w.min_stroke_margin_m, 0.0) << "beyond the configured stroke margin";
      EXPECT_GE(w.min_stroke_margin_m + c.stroke_margin_m, 0.010);
    }
  }
  EXPECT_NEAR(c.limits.acceleration[kRoll], deg_to_rad(500), 1e-9);
  EXPECT_NEAR(c.limits.acceleration[kSurge], 0.5 * kGravity_m_s2, 1e-3);
  EXPECT_DOUBLE_EQ(c.limits.payload_kg, 500.0);
}

TEST(Stewart, VelocityRatingsNeedNoMoreThanTheActuatorSpeedAtHome) {
  const auto& c = default_cfg();
  const Stewart st(c);
  for (int d = 0; d < 6; ++d) {
    std::array<double, 6> rate{};
    rate[d] = c.limits.velocity[d];
    const LegLengths ld = st.leg_rates(PlatformPose{}, PlatformPose::from_array(rate));
    for (double v : ld) EXPECT_LE(std::abs(v), c.actuator.max_speed_m_s) << "dof " << d;
  }
}

TEST(Stewart, UnreachablePosesAreFlagged) {
  const Stewart st(default_cfg());
  WorkspaceCheck w = st.check(PlatformPose{0, 0, 0.25, 0, 0, 0});  // far below: legs too short
  EXPECT_FALSE(w.stroke_ok);
  EXPECT_FALSE(w.reachable);
  EXPECT_LT(w.min_stroke_margin_m, 0.0);
  w = st.check(PlatformPose{0, 0, -0.2, 0, 0, 0});  // far above: legs too long
  EXPECT_FALSE(w.stroke_ok);
  w = st.check(pose_deg(0, 0, 0, 45, 0, 0));
  EXPECT_FALSE(w.reachable);
  w = st.check(PlatformPose{std::nan(""), 0, 0, 0, 0, 0});
  EXPECT_FALSE(w.reachable);
  EXPECT_FALSE(w.stroke_ok);
  EXPECT_FALSE(w.condition_ok);

  // Cones, clearance and conditioning each on their own: tighten one limit at a time.
  PlatformConfig c = default_cfg();
  c.platform_cone_max_rad = deg_to_rad(20);
  w = Stewart(c).check(pose_deg(0, 0, 0, 0, 25, 0));
  EXPECT_TRUE(w.stroke_ok);
  EXPECT_FALSE(w.cones_ok);
  EXPECT_FALSE(w.reachable);
  c = default_cfg();
  c.leg_diameter_m = 0.16;  // fatter than the 0.139 m platform pair spacing
  w = Stewart(c).check(PlatformPose{});
  EXPECT_FALSE(w.clearance_ok);
  EXPECT_FALSE(w.reachable);
  c = default_cfg();
  c.condition_max = 1.5;
  w = Stewart(c).check(PlatformPose{});
  EXPECT_FALSE(w.condition_ok);
  EXPECT_FALSE(w.reachable);
}

TEST(Stewart, ConditionNumberGrowsTowardsASingularity) {
  const Stewart st(default_cfg());
  const double home = st.condition_number(PlatformPose{});
  EXPECT_GT(home, 1.0);
  EXPECT_LT(home, 5.0);
  // This geometry loses rank at yaw = 90 deg (found numerically, see docs): kappa rises
  // monotonically towards it.
  double prev = home;
  for (double yaw : {20.0, 40.0, 60.0, 80.0, 89.0}) {
    const double k = st.condition_number(pose_deg(0, 0, 0, 0, 0, yaw));
    EXPECT_GT(k, prev) << "yaw " << yaw;
    prev = k;
  }
  EXPECT_GT(prev, 20 * home);
  EXPECT_GT(st.condition_number(pose_deg(0, 0, 0, 0, 0, 90)), 1e6);  // singular
  EXPECT_FALSE(st.check(pose_deg(0, 0, 0, 0, 0, 90)).condition_ok);
}

TEST(Stewart, SegmentClearanceMatchesAHandComputedCase) {
  // Two legs whose axes cross at a known distance: build a config with legs 0 and 1 placed by
  // hand and all others far away, then compare the reported gap.
  PlatformConfig c = default_cfg();
  c.leg_diameter_m = 0.0;
  c.leg_clearance_min_m = 0.0;
  c.condition_max = 1e12;
  c.b_F[0] = {-0.3, 0.0, 0.0};
  c.a_P[0] = {0.3, 0.0, 0.0};    // leg 0 from (-0.3,0,0) to (0.3,0,-h)
  c.b_F[1] = {0.3, 0.05, 0.0};
  c.a_P[1] = {-0.3, 0.05, 0.0};  // leg 1 from (0.3,0.05,0) to (-0.3,0.05,-h): crosses at mid
  const WorkspaceCheck w = Stewart(c).check(PlatformPose{});
  // The two axes cross at mid-height, 0.05 m apart in y.
  EXPECT_EQ(w.closest_legs[0], 0);
  EXPECT_EQ(w.closest_legs[1], 1);
  EXPECT_NEAR(w.min_clearance_m, 0.05, 1e-12);
}

TEST(Stewart, InverseForwardCheckAndRatesAllocateNothing) {
  const Stewart st(default_cfg());
  const PlatformPose q = pose_deg(0.03, -0.02, 0.05, 12, -8, 15);
  const PlatformPose qd{0.1, 0.1, 0.1, 0.2, 0.2, 0.2};
  LegLengths legs = st.inverse(q);
  double sink = 0;
  wavecue::test::AllocationCounter counter;
  for (int k = 0; k < 1000; ++k) {
    const LegLengths l = st.inverse(q);
    const FkResult r = st.forward(l, PlatformPose{});
    const WorkspaceCheck w = st.check(r.pose);
    const LegLengths ld = st.leg_rates(q, qd);
    sink += l[0] + r.pose.x_m + w.min_clearance_m + ld[0] + st.condition_number(q);
    sink += st.forward(legs, q).max_residual_m;
  }
  EXPECT_EQ(counter.allocations(), 0u);
  EXPECT_TRUE(std::isfinite(sink));
}

TEST(Stewart, FastCheckAgreesWithTheFullCheckOnEveryFlagButConditioning) {
  // Dense random sample over a box 1.6x Table 1 (so every flag is seen both ways), plus
  // non-finite poses: the fast check must give the same legs, margins and flags, skip only κ.
  const Stewart st(default_cfg());
  std::mt19937_64 rng(20261214);
  std::uniform_real_distribution<double> u(-1.6, 1.6);
  int n_unreach = 0, n_stroke = 0, n_cone = 0, n_clear = 0;
  for (int k = 0; k < 200000; ++k) {
    PlatformPose q{0.085 * u(rng), 0.085 * u(rng), 0.085 * u(rng), deg_to_rad(25) * u(rng),
                   deg_to_rad(25) * u(rng), deg_to_rad(30) * u(rng)};
    if (k % 5000 == 0) q.pitch_rad = std::nan("");
    const WorkspaceCheck full = st.check(q);
    const WorkspaceCheck fast = st.check(q, CheckLevel::kFast);
    WorkspaceCheck fused;
    const LegLengths legs = st.inverse_and_check(q, fused);
    const LegLengths ik = st.inverse(q);
    ASSERT_EQ(fast.stroke_ok, full.stroke_ok) << k;
    ASSERT_EQ(fast.cones_ok, full.cones_ok) << k;
    ASSERT_EQ(fast.clearance_ok, full.clearance_ok) << k;
    ASSERT_EQ(fused.stroke_ok, full.stroke_ok) << k;
    ASSERT_EQ(fused.cones_ok, full.cones_ok) << k;
    ASSERT_EQ(fused.clearance_ok, full.clearance_ok) << k;
    ASSERT_EQ(fast.reachable, full.stroke_ok && full.cones_ok && full.clearance_ok) << k;
    ASSERT_FALSE(fast.condition_checked);
    ASSERT_TRUE(full.condition_checked);
    ASSERT_TRUE(std::isnan(fast.condition_number));
    if (std::isfinite(q.pitch_rad)) {
      ASSERT_EQ(fast.min_stroke_margin_m, full.min_stroke_margin_m) << k;
      ASSERT_EQ(fast.min_cone_margin_rad, full.min_cone_margin_rad) << k;
      ASSERT_EQ(fast.min_clearance_m, full.min_clearance_m) << k;
      for (int i = 0; i < kLegCount; ++i) {
        ASSERT_EQ(legs[i], ik[i]) << k;  // the fused IK is the plain IK, bit for bit
        ASSERT_EQ(fused.legs_m[i], ik[i]) << k;
      }
    }
    n_unreach += full.reachable ? 0 : 1;
    n_stroke += full.stroke_ok ? 0 : 1;
    n_cone += full.cones_ok ? 0 : 1;
    n_clear += full.clearance_ok ? 0 : 1;
  }
  // The sample must exercise the flags, or the agreement above proves little.
  EXPECT_GT(n_unreach, 1000);
  EXPECT_GT(n_stroke, 1000);
  EXPECT_GT(n_cone, 0);
  EXPECT_GT(n_clear, 0);
  RecordProperty("failed_stroke", n_stroke);
  RecordProperty("failed_cone", n_cone);
  RecordProperty("failed_clearance", n_clear);
}

TEST(Stewart, FastCheckAllocatesNothing) {
  const Stewart st(default_cfg());
  const PlatformPose q = pose_deg(0.03, -0.02, 0.05, 12, -8, 15);
  double sink = 0;
  wavecue::test::AllocationCounter counter;
  for (int k = 0; k < 1000; ++k) {
    WorkspaceCheck w;
    const LegLengths l = st.inverse_and_check(q, w);
    sink += l[0] + w.min_clearance_m + st.check(q, CheckLevel::kFast).min_cone_margin_rad;
  }
  EXPECT_EQ(counter.allocations(), 0u);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
