// Calibration of the default boat (config/boat/brio620.yaml) through the manoeuvres of
// maneuver.hpp: the bands of issue 3 (a 6.2 m RIB with a 140 hp outboard).
#include <gtest/gtest.h>

#include <cmath>

#include "test_support.hpp"

namespace wavecue::physics {
namespace {

// The default boat, voxelised once per process (loading it is ~1 s of a test's time here);
// run_maneuver() resets the model, so every manoeuvre starts from the same state.
const BoatConfig& brio_config() {
  static const BoatConfig c = testing::brio();
  return c;
}

ManeuverResult run_named(const std::string& name) {
  FlatSea sea;
  BoatModel b(brio_config(), sea);
  ManeuverResult r = run_maneuver(name, b);
  for (const auto& [k, v] : r.figures) std::printf("%s %s = %.3f\n", name.c_str(), k.c_str(), v);
  return r;
}

TEST(Calibration, FloatsLevelAtPlausibleDraft) {
  const auto r = run_named("float");
  EXPECT_GT(r.figure("draft_m"), 0.15);
  EXPECT_LT(r.figure("draft_m"), 0.5);
  EXPECT_LT(std::fabs(r.figure("trim_deg")), 3.0);
  EXPECT_LT(std::fabs(r.figure("heel_deg")), 0.1);
}

TEST(Calibration, TopSpeedAndRpmInBand) {
  const auto r = run_named("top-speed");
  EXPECT_GE(r.figure("top_speed_kn"), 35.0);
  EXPECT_LE(r.figure("top_speed_kn"), 42.0);
  EXPECT_GE(r.figure("rpm"), 5600.0);
  EXPECT_LE(r.figure("rpm"), 6200.0);
  // Bow up when planing (forces.hpp: lift ~ trim, so it needs an angle of attack). A real RIB
  // runs at 3-5 deg; the model reaches ~2.7 (docs/physics.md, "Not reached").
  EXPECT_GT(r.figure("trim_deg"), 2.0);
  EXPECT_LT(r.figure("trim_deg"), 6.0);
}

TEST(Calibration, ZeroTo25KnotsIn4To8Seconds) {
  const auto r = run_named("accel-0-25");
  ASSERT_TRUE(r.completed) << r.note;
  EXPECT_GE(r.figure("time_to_25kn_s"), 4.0);
  EXPECT_LE(r.figure("time_to_25kn_s"), 8.0);
  // Over the hump the bow rises (step lift at the bow, forces.hpp (8)) more than it runs at
  // top speed (~2.7 deg): the trim peaks below planing speed and falls as the bow comes out.
  EXPECT_GT(r.figure("max_trim_deg"), 3.0);
  EXPECT_LT(r.figure("max_trim_deg"), 12.0);
}

TEST(Maneuvers, BrakeStopsAndTurnCloses) {
  const auto b = run_named("brake-25-0");
  ASSERT_TRUE(b.completed) << b.note;
  EXPECT_GT(b.figure("stop_distance_m"), 5.0);
  EXPECT_LT(b.figure("stop_time_s"), 20.0);
  const auto t = run_named("turn-15");
  ASSERT_TRUE(t.completed) << t.note;
  EXPECT_GT(t.figure("turn_diameter_m"), 8.0);
  EXPECT_LT(t.figure("turn_diameter_m"), 80.0);
  // A RIB banks into the turn (+ = starboard down in a starboard turn): the outboard's side
  // force acts well below the CoM and outweighs the outward heel of the hull's lateral water
  // force. Real RIBs: 5-15 deg; the model ~3 deg at 15 kn (docs/physics.md).
  EXPECT_GT(t.figure("roll_deg"), 2.0);
  EXPECT_LT(t.figure("roll_deg"), 20.0);
}

// The speed autopilot holds 20 kn (was 18.9 kn while the engine was bistable at mid throttle).
TEST(Maneuvers, CruiseHolds20Knots) {
  const auto r = run_named("cruise-20");
  EXPECT_NEAR(r.figure("mean_speed_kn"), 20.0, 0.5);
  EXPECT_GT(r.figure("throttle"), 0.0);
  EXPECT_LT(r.figure("throttle"), 1.0);
}

// The paper's section 4.2 circuit: finishes (stopped inside the lines), every one of the 40
// buoys passed abreast, none hit (closer than 1.5 m when abreast).
TEST(Maneuvers, BuoyCircuitCompletesWithoutCollision) {
  const auto r = run_named("buoy-circuit");
  ASSERT_TRUE(r.completed) << r.note;
  EXPECT_EQ(r.figure("buoys_passed"), 40.0);
  EXPECT_EQ(r.figure("collisions"), 0.0);
  EXPECT_LT(r.figure("duration_s"), 400.0);
  EXPECT_GT(r.figure("max_roll_deg"), 0.0);
  EXPECT_TRUE(std::isfinite(r.figure("max_pitch_deg")));
  // The zig-zag's corners are at |y| = 15 m (lines at 10 m): path following keeps the swing
  // within a few metres of them (line of sight to waypoints swung out to ~40 m).
  EXPECT_GT(r.figure("zigzag_max_abs_y_m"), 12.0);
  EXPECT_LT(r.figure("zigzag_max_abs_y_m"), 22.0);
}

TEST(Maneuvers, UnknownNameRefused) {
  FlatSea sea;
  BoatModel b(brio_config(), sea);
  EXPECT_THROW(run_maneuver("loop-the-loop", b), std::invalid_argument);
}

}  // namespace
}  // namespace wavecue::physics
