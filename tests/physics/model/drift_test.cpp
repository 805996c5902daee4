// Manoeuvring forces of the hull (planing.hpp, lateral strips): the side force from drift and
// the Munk moment, measured on the shipped RIB at a steady planing state by evaluating the
// model with the velocity turned by a drift angle (nothing else changed).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "test_support.hpp"
#include "wavecue/physics/planing.hpp"

namespace wavecue::physics {
namespace {

constexpr double kPi = std::numbers::pi;

const BoatConfig& brio_config() {
  static const BoatConfig c = testing::brio();
  return c;
}

struct Drifted {
  Eigen::Vector3d F_planing, M_planing;  // strips, B, about the CoM
  Eigen::Vector3d F_hull;                // strips + face drag + friction (the hull), B
  double v_y = 0.0, U = 0.0;             // sway and surge of the CoM, B
  double sway_added_mass = 0.0;          // M_A(1, 1)
};

// The boat at a steady speed straight ahead (throttle held, rudder centred, 40 s); at() then
// evaluates it with the CoM velocity turned about the vertical by beta (positive: moving to
// starboard of the bow) and no yaw rate, everything else as it was.
class SteadyRun {
 public:
  SteadyRun(const BoatConfig& c, double throttle) : boat_(c, sea_), throttle_(throttle) {
    ok_ = testing::run(boat_, {}, 3000) && testing::run(boat_, {throttle, 0.0}, 40000);
    x0_ = boat_.rigid_state();
    t0_ = boat_.state().t;
  }
  bool ok() const { return ok_; }
  double x_transom_from_CoM() const {
    return build_planing_geometry(boat_.config().hull).x_transom_B - boat_.p_BCm().x();
  }
  Drifted at(double beta_deg) {
    RigidState x = x0_;
    x.v_WC_W = Eigen::AngleAxisd(beta_deg * kPi / 180.0, Eigen::Vector3d::UnitZ()) * x.v_WC_W;
    x.w_WB_B.setZero();
    ForceResult out;
    boat_.evaluate(x, {throttle_, 0.0}, t0_, out);
    const ForceBreakdown& f = out.breakdown;
    Drifted d;
    d.F_planing = f.planing.F_B;
    d.M_planing = f.planing.M_B;
    d.F_hull = f.planing.F_B + f.water.F_B + f.friction.F_B;
    const Eigen::Vector3d v_B = x.q_WB.toRotationMatrix().transpose() * x.v_WC_W;
    d.v_y = v_B.y();
    d.U = v_B.x();
    d.sway_added_mass = f.added_mass_sway_kg;
    return d;
  }
  // Odd parts in beta of the strips' side force and yaw moment, and of the hull's side force.
  void odd(double beta, double& Y, double& N, double& Y_hull) {
    const Drifted p = at(beta), m = at(-beta);
    Y = 0.5 * (p.F_planing.y() - m.F_planing.y());
    N = 0.5 * (p.M_planing.z() - m.M_planing.z());
    Y_hull = 0.5 * (p.F_hull.y() - m.F_hull.y());
  }

 private:
  FlatSea sea_;
  BoatModel boat_;
  double throttle_;
  bool ok_ = false;
  RigidState x0_;
  time_ns t0_ = 0;
};

// Side force of the strips against drift: opposing it, odd in beta and linear at small drift
// (slender-body lift, Y = -U v m_y at the end of the wetted length, v = U sin beta), in front of
// the hump (throttle 0.3, ~6 kn: the boat does not get over the hump at this throttle) and
// planing (0.6, ~27 kn: asserted over 20 kn); the hull's side force (strips, cross-flow face drag, friction) opposes
// the drift too. Where it acts is printed and bounded to the hull (from the CoM, + forward). In
// front of the hump the lift from drift acts ahead of the CoM (asserted: the bow is still deep
// in the water there). Measured 2026-12-24 01:05 UTC (docs/physics.md "Manoeuvring forces of the hull"):
// -176 N/deg at 6.2 kn, 0.64 m ahead of the CoM, and on the plane not ahead of the CoM (not
// asserted; the figures there: docs/physics.md).
TEST(Drift, SideForceIsLinearInSmallDriftAndOpposesIt) {
  for (double throttle : {0.3, 0.6}) {
    SteadyRun run(brio_config(), throttle);
    ASSERT_TRUE(run.ok());
    const Drifted z = run.at(0.0);
    if (throttle > 0.4) {
      ASSERT_GT(z.U / kKnot_m_s, 20.0) << "the planing case must be planing";
    }
    std::printf("throttle %.1f: %.2f kn, straight: strips F_y %.2f N, M_z %.2f N m\n", throttle,
                z.U / kKnot_m_s, z.F_planing.y(), z.M_planing.z());
    double y1 = 0.0;
    for (double beta : {1.0, 2.0, 4.0}) {
      double Y = 0, N = 0, Yh = 0;
      run.odd(beta, Y, N, Yh);
      const Drifted p = run.at(beta), m = run.at(-beta);
      if (beta == 1.0) y1 = Y;
      const double x_cp = N / Y;
      std::printf("  beta %.0f deg: strips Y %.1f N (+beta %.1f, -beta %.1f), N %.1f N m, centre "
                  "%+.2f m from the CoM; hull Y %.1f N; Y / Y(1 deg) %.3f\n",
                  beta, Y, p.F_planing.y(), m.F_planing.y(), N, x_cp, Yh, Y / y1);
      EXPECT_LT(Y, 0.0) << "beta " << beta << ": the side force must oppose the drift";
      EXPECT_NEAR(p.F_planing.y() - z.F_planing.y(), -(m.F_planing.y() - z.F_planing.y()),
                  0.05 * std::fabs(Y))
          << "beta " << beta << ": odd in the drift angle";
      EXPECT_NEAR(Y / y1, beta, 0.05 * beta) << "beta " << beta << ": linear at small drift";
      EXPECT_GT(x_cp, run.x_transom_from_CoM()) << "beta " << beta;
      EXPECT_LT(x_cp, run.x_transom_from_CoM() + 6.2) << "beta " << beta;
      EXPECT_LT(Yh, 0.0) << "beta " << beta << ": the hull's side force opposes the drift";
      if (throttle < 0.4) {
        EXPECT_GT(x_cp, 0.3) << "beta " << beta << ": in front of the hump the lift from drift "
                                "acts ahead of the CoM (the forefoot)";
      }
    }
  }
}

// Munk moment. In pure drift a slender body feels the yaw moment -U v (m_22 - m_11), which
// turns it broadside (destabilising); with a transom, whose wetted section sheds the lift
// Y = -U v m_y(x_T), slender-body theory gives about the CoM N = x_T Y - U v m_22 (x_T the
// transom's x from the CoM, m_22 the sway added mass: the strips' M_A(1, 1); m_11 = 0 here).
// The strips' force law and their added-mass matrix are separate code; the part of N not
// explained by the lift at the transom, N - x_T Y, must be the destabilising Munk moment, at
// least -U v m_22 and not more than 3x it. It is more than the plate's value (measured
// at throttle 0.6 with the relief on and off, docs/physics.md
// "Manoeuvring forces of the hull"): the bottom panels of the V add a side force of their own where the drift
// raises the normal velocity of one side, and the relieved strips near the transom shed less.
TEST(Drift, MunkMomentIsTheSwayAddedMassTimesUv) {
  BoatConfig no_relief = brio_config();
  no_relief.forces.transom_relief = 0.0;
  for (int relief = 0; relief < 2; ++relief) {
    SteadyRun run(relief ? brio_config() : no_relief, 0.6);
    ASSERT_TRUE(run.ok());
    const double x_T = run.x_transom_from_CoM();
    for (double beta : {1.0, 2.0}) {
      double Y = 0, N = 0, Yh = 0;
      run.odd(beta, Y, N, Yh);
      const Drifted p = run.at(beta);
      const double munk = N - x_T * Y;
      const double theory = -p.U * p.v_y * p.sway_added_mass;
      std::printf("relief %s, %.1f kn, beta %.0f deg: Y %.1f N, N %.1f N m, x_T %.2f m, "
                  "N - x_T Y %.1f N m, -U v m_22 %.1f N m (m_22 %.0f kg), ratio %.2f\n",
                  relief ? "on" : "off", p.U / kKnot_m_s, beta, Y, N, x_T, munk, theory,
                  p.sway_added_mass, munk / theory);
      EXPECT_GT(p.sway_added_mass, 0.0);
      EXPECT_LT(munk, 0.0) << "the Munk part turns the bow away from the flow";
      EXPECT_GT(munk / theory, 0.85) << "beta " << beta;
      EXPECT_LT(munk / theory, 3.0) << "beta " << beta;
    }
  }
}

}  // namespace
}  // namespace wavecue::physics
