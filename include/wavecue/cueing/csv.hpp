#pragma once
// CSV input of the offline washout (`wavecue washout --in FILE.csv`).
// Header row with at least the columns t_s, fx, fy, fz (specific force at the head, H axes,
// FRD, m/s^2; at rest 0, 0, -9.80665) and wx, wy, wz (angular velocity, rad/s), any order,
// extra columns ignored. Time strictly increasing with a fixed step (within 1 %), since the
// washout's filters are designed for one sample period.
// Any problem throws std::runtime_error with ONE line naming the row and the column:
//   "in.csv: row 12 (line 13), column fy: 'abc' is not a number"

#include <istream>
#include <string>
#include <vector>

#include "wavecue/core/types.hpp"

namespace wavecue::cueing {

struct CueCsv {
  std::vector<MotionCue> cues;
  double sample_period_s = 0;  // the (fixed) time step of the file
};

CueCsv read_cue_csv(std::istream& in, const std::string& name);

}  // namespace wavecue::cueing
