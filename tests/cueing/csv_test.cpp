#include "wavecue/cueing/csv.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <stdexcept>
#include <string>

using namespace wavecue;
using namespace wavecue::cueing;

namespace {

std::string error_of(const std::string& text) {
  std::istringstream in(text);
  try {
    read_cue_csv(in, "in.csv");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

const char* kHeader = "t_s,fx,fy,fz,wx,wy,wz\n";

}  // namespace

TEST(CueCsv, ReadsColumnsInAnyOrderAndIgnoresExtras) {
  std::istringstream in(
      "wz,t_s,fx,fy,fz,wx,wy,comment\n"
      "0.3,0.000,1,2,-9.8,0.1,0.2,a\n"
      "0.3,0.001,1,2,-9.8,0.1,0.2,b\n"
      "\n");
  const auto c = read_cue_csv(in, "in.csv");
  ASSERT_EQ(c.cues.size(), 2u);
  EXPECT_NEAR(c.sample_period_s, 0.001, 1e-15);
  EXPECT_EQ(c.cues[1].t, 1'000'000);
  EXPECT_DOUBLE_EQ(c.cues[0].f_H_H[1], 2.0);
  EXPECT_DOUBLE_EQ(c.cues[0].w_WH_H[2], 0.3);
}

TEST(CueCsv, MissingColumnIsNamed) {
  const auto e = error_of("t_s,fx,fy,fz,wx,wz\n0,0,0,-9.8,0,0\n");
  EXPECT_NE(e.find("missing column wy"), std::string::npos) << e;
}

TEST(CueCsv, NonNumberNamesRowAndColumn) {
  const auto e = error_of(std::string(kHeader) + "0,0,0,-9.8,0,0,0\n0.001,0,abc,-9.8,0,0,0\n");
  EXPECT_NE(e.find("row 2 (line 3), column fy: 'abc' is not a number"), std::string::npos) << e;
}

TEST(CueCsv, NanAndInfAreRefused) {
  auto e = error_of(std::string(kHeader) + "0,0,0,nan,0,0,0\n");
  EXPECT_NE(e.find("row 1 (line 2), column fz"), std::string::npos) << e;
  EXPECT_NE(e.find("not finite"), std::string::npos) << e;
  e = error_of(std::string(kHeader) + "0,0,0,-9.8,0,0,0\n0.001,0,0,-9.8,0,inf,0\n");
  EXPECT_NE(e.find("row 2 (line 3), column wy"), std::string::npos) << e;
}

TEST(CueCsv, NonIncreasingTimeIsRefused) {
  auto e = error_of(std::string(kHeader) + "0,0,0,-9.8,0,0,0\n0,0,0,-9.8,0,0,0\n");
  EXPECT_NE(e.find("row 2 (line 3), column t_s"), std::string::npos) << e;
  EXPECT_NE(e.find("not after"), std::string::npos) << e;
  e = error_of(std::string(kHeader) + "0,0,0,-9.8,0,0,0\n0.001,0,0,-9.8,0,0,0\n"
                                      "0.0005,0,0,-9.8,0,0,0\n");
  EXPECT_NE(e.find("row 3 (line 4), column t_s"), std::string::npos) << e;
}

TEST(CueCsv, UnevenStepIsRefused) {
  const auto e = error_of(std::string(kHeader) + "0,0,0,-9.8,0,0,0\n0.001,0,0,-9.8,0,0,0\n"
                                                 "0.003,0,0,-9.8,0,0,0\n");
  EXPECT_NE(e.find("row 3 (line 4), column t_s: step"), std::string::npos) << e;
}

TEST(CueCsv, WrongFieldCountAndEmptyFile) {
  auto e = error_of(std::string(kHeader) + "0,0,0,-9.8,0,0\n");
  EXPECT_NE(e.find("row 1 (line 2): 6 fields, header has 7"), std::string::npos) << e;
  e = error_of("");
  EXPECT_NE(e.find("empty file"), std::string::npos) << e;
  e = error_of(std::string(kHeader) + "0,,0,-9.8,0,0,0\n");
  EXPECT_NE(e.find("column fx: '' is not a number"), std::string::npos) << e;
}
