#include "wavecue/rt/helm.hpp"

#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "wavecue/config/node.hpp"

namespace wavecue::rt {
namespace {

TEST(ScenarioHelm, InterpolatesAndHoldsEnds) {
  const auto h = ScenarioHelm::load_string(R"(
helm_scenario:
  points:
    - {t_s: 1.0, throttle: 0.0, rudder_deg: 0.0}
    - {t_s: 3.0, throttle: 1.0, rudder_deg: 20.0}
    - {t_s: 4.0, throttle: -0.5, rudder_deg: -10.0}
)", "s.yaml");
  double t = 9, r = 9;
  h.at(0, t, r);
  EXPECT_DOUBLE_EQ(t, 0.0);
  h.at(2 * kNsPerS, t, r);
  EXPECT_DOUBLE_EQ(t, 0.5);
  EXPECT_DOUBLE_EQ(r, deg_to_rad(10.0));
  h.at(3500 * kNsPerMs, t, r);
  EXPECT_DOUBLE_EQ(t, 0.25);
  h.at(100 * kNsPerS, t, r);
  EXPECT_DOUBLE_EQ(t, -0.5);
  EXPECT_DOUBLE_EQ(h.duration_s(), 4.0);
  wavecue::test::AllocationCounter c;
  for (int i = 0; i < 10000; ++i) h.at(i * kNsPerMs, t, r);
  EXPECT_EQ(c.allocations(), 0u);
}

TEST(ScenarioHelm, BadFilesRefused) {
  EXPECT_THROW(ScenarioHelm::load_string("helm_scenario:\n  points:\n    - {t_s: 1, throttle: 2, rudder_deg: 0}\n", "a"),
               config::ConfigError);
  EXPECT_THROW(ScenarioHelm::load_string("helm_scenario:\n  points:\n    - {t_s: 1, throttle: 0, rudder_deg: 0}\n"
                                         "    - {t_s: 1, throttle: 0, rudder_deg: 0}\n", "b"),
               config::ConfigError);
  EXPECT_THROW(ScenarioHelm::load_string("helm_scenario:\n  points:\n    - {t_s: 1, throttle: 0, rudder: 0}\n", "c"),
               config::ConfigError);
}

TEST(ScenarioHelm, ShippedBuoyCircuitLoads) {
  const auto h = ScenarioHelm::load_file("config/rt/helm/buoy_circuit.yaml");
  EXPECT_GT(h.size(), 10u);
  EXPECT_GT(h.duration_s(), 30.0);
}

TEST(CanHelm, RoundTripAndRefusals) {
  std::uint8_t d[8] = {};
  encode_can_helm(0.75, deg_to_rad(-12.5), 7, d);
  CanHelmValue v;
  ASSERT_TRUE(decode_can_helm(false, 6, d, v));
  EXPECT_NEAR(v.throttle, 0.75, 1e-4);
  EXPECT_NEAR(rad_to_deg(v.rudder_rad), -12.5, 0.01);
  EXPECT_EQ(v.counter, 7);
  CanHelmValue untouched{9, 9, 9};
  EXPECT_FALSE(decode_can_helm(false, 5, d, untouched));  // wrong DLC
  EXPECT_FALSE(decode_can_helm(true, 6, d, untouched));   // FD
  std::uint8_t bad[6] = {0x11, 0x27, 0, 0, 0, 1};          // throttle 10001
  EXPECT_FALSE(decode_can_helm(false, 6, bad, untouched));
  d[5] = 0;                                               // helm sensor invalid
  EXPECT_FALSE(decode_can_helm(false, 6, d, untouched));
  EXPECT_EQ(untouched.throttle, 9);
}

TEST(Evdev, AxisScaling) {
  AxisRange r{0, 255};
  EXPECT_DOUBLE_EQ(scale_axis(0, r, false), -1.0);
  EXPECT_DOUBLE_EQ(scale_axis(255, r, false), 1.0);
  EXPECT_NEAR(scale_axis(128, r, false), 0.0039, 1e-3);
  EXPECT_DOUBLE_EQ(scale_axis(0, r, true), 1.0);
  EXPECT_DOUBLE_EQ(scale_axis(1000, r, false), 1.0);  // clamped
  EXPECT_DOUBLE_EQ(scale_axis(5, AxisRange{3, 3}, false), 0.0);
}

TEST(Evdev, MissingDeviceIsAClearError) {
  EvdevHelm e;
  HelmSeqlock out;
  try {
    e.start({"/dev/input/event-does-not-exist", 1, 0, true, 0.5, -1}, out);
    ADD_FAILURE();
  } catch (const std::runtime_error& ex) {
    EXPECT_NE(std::string(ex.what()).find("event-does-not-exist"), std::string::npos);
    EXPECT_NE(std::string(ex.what()).find("helm.source"), std::string::npos);
  }
}

}  // namespace
}  // namespace wavecue::rt
