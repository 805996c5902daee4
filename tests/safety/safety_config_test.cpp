// Safety config: the shipped file loads; values above the platform's rating, unknown keys and
// inconsistent sets are refused with the file, the key and the allowed range.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "wavecue/config/node.hpp"
#include "wavecue/kinematics/platform_config.hpp"
#include "wavecue/safety/safety_config.hpp"

using namespace wavecue;

namespace {
std::string default_text() {
  std::ifstream f(safety::default_safety_config_path());
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}
std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  if (p != std::string::npos) s.replace(p, from.size(), to);
  return s;
}
std::string error_of(const std::string& text, const kinematics::PlatformConfig& pf) {
  try {
    safety::load_safety_string(text, "test.yaml", pf);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(SafetyConfig, DefaultLoadsWithTable1Values) {
  const auto pf = kinematics::load_platform_config(kinematics::default_platform_config_path());
  const auto c = safety::load_safety_file(safety::default_safety_config_path(), pf);
  EXPECT_DOUBLE_EQ(c.axis[2].x_hi, 0.085);
  EXPECT_NEAR(c.axis[4].x_hi, deg_to_rad(25), 1e-12);
  EXPECT_NEAR(c.axis[5].x_hi, deg_to_rad(30), 1e-12);
  EXPECT_NEAR(c.axis[3].a_max, deg_to_rad(500), 1e-9);
  EXPECT_NEAR(c.axis[0].a_max, 0.5 * kGravity_m_s2, 1e-3);
  EXPECT_EQ(c.period_ns, kNsPerMs);
  EXPECT_GT(c.leg_hi_m, c.leg_lo_m);
}

TEST(SafetyConfig, RefusesLimitsAboveTheMechanicalRating) {
  const auto pf = kinematics::load_platform_config(kinematics::default_platform_config_path());
  const std::string t = default_text();
  std::string e = error_of(replace(t, "pitch_deg: 25", "pitch_deg: 26"), pf);
  EXPECT_NE(e.find("test.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("pitch_deg"), std::string::npos) << e;
  EXPECT_NE(e.find("26"), std::string::npos) << e;
  EXPECT_NE(e.find("out of range"), std::string::npos) << e;
  e = error_of(replace(t, "roll_deg_s2: 500", "roll_deg_s2: 600"), pf);
  EXPECT_NE(e.find("roll_deg_s2"), std::string::npos) << e;
  e = error_of(replace(t, "heave_m_s2: 4.903", "heave_m_s2: 5.5"), pf);
  EXPECT_NE(e.find("heave_m_s2"), std::string::npos) << e;
  e = error_of(replace(t, "speed_max_m_s: 0.40", "speed_max_m_s: 0.5"), pf);
  EXPECT_NE(e.find("speed_max_m_s"), std::string::npos) << e;
  e = error_of(replace(t, "stroke_margin_m: 0.010", "stroke_margin_m: 0.001"), pf);
  EXPECT_NE(e.find("stroke_margin_m"), std::string::npos) << e;
}

TEST(SafetyConfig, RefusesInconsistentAndUnknown) {
  const auto pf = kinematics::load_platform_config(kinematics::default_platform_config_path());
  const std::string t = default_text();
  // Jerk so low that braking from full speed needs more than half the box.
  std::string e = error_of(replace(t, "heave_m_s3: 490", "heave_m_s3: 2"), pf);
  EXPECT_NE(e.find("heave_m_s3"), std::string::npos) << e;
  EXPECT_NE(e.find("inconsistent"), std::string::npos) << e;
  e = error_of(replace(t, "stale_cycles: 20", "stale_cycle: 20"), pf);
  EXPECT_NE(e.find("stale_cycle"), std::string::npos) << e;
  e = error_of(replace(t, "overrun_max: 20", "overrun_max: 5000"), pf);
  EXPECT_NE(e.find("overrun_max"), std::string::npos) << e;
  e = error_of(replace(t, "fk_tolerance_m: 0.005", "fk_tolerance_m: .nan"), pf);
  EXPECT_NE(e.find("fk_tolerance_m"), std::string::npos) << e;
  // A stroke margin so large that the settled pose falls outside the usable stroke.
  e = error_of(replace(t, "stroke_margin_m: 0.010", "stroke_margin_m: 0.07"), pf);
  EXPECT_NE(e.find("settled"), std::string::npos) << e;
}
