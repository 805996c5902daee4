#pragma once
// Evaluation of a washout tuning on a manoeuvre: the vestibular model (vestibular.hpp) is run
// on the boat's cue and on the platform's commanded motion (ClassicalWashout internals f_P_P,
// w_FP_P) and the two perceived signals are compared per axis:
//   rms_error    sqrt(mean((p_platform - p_boat)^2))
//   correlation  Pearson correlation of p_platform and p_boat (NaN if either is constant)
//   false cues   an episode (maximal run of samples) where the platform's perceived cue is
//                above the axis threshold and of the opposite sign to the boat's perceived cue:
//                |p_pf| > thr and p_pf * p_boat < 0. Thresholds: EvaluationConfig (config.hpp).
// Not real-time code (allocates, keeps traces).

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "wavecue/core/types.hpp"
#include "wavecue/cueing/config.hpp"

namespace wavecue::cueing {

struct AxisMetrics {
  double rms_error = 0;
  double correlation = 0;
  double boat_rms = 0;       // RMS of the boat's perceived cue
  double platform_rms = 0;   // RMS of the platform's perceived cue
  int false_cues = 0;        // episodes
  double false_cue_s = 0;    // total time in false-cue episodes
};

struct ManoeuvreEvaluation {
  std::string name;
  std::size_t steps = 0;
  std::array<AxisMetrics, 3> specific_force{};  // x, y, z
  std::array<AxisMetrics, 3> angular_rate{};    // roll, pitch, yaw
  std::array<double, 6> peak_abs{};             // max |x|,|y|,|z| m, |roll|,|pitch|,|yaw| rad
  std::uint64_t steps_beyond_limits = 0;        // steps flagged kPoseBeyondLimits
  double max_tilt_rate_rad_s = 0;               // max |tilt rate| over the run
};

/// One row per step, for plots (scripts/plot_cueing.py) and the CLI's --trace.
struct TraceRow {
  double t_s;
  std::array<double, 3> f_boat, w_boat;        // boat cue
  std::array<double, 3> f_pf, w_pf;            // platform's commanded cue
  std::array<double, 3> pf_boat, pw_boat;      // perceived, boat
  std::array<double, 3> pf_pf, pw_pf;          // perceived, platform
  std::array<double, 6> pose;                  // x y z m, roll pitch yaw rad
  std::array<double, 2> tilt;                  // roll, pitch tilt rad
};

ManoeuvreEvaluation evaluate(const CueingConfig& cfg, const std::string& name,
                             std::span<const MotionCue> cues, std::vector<TraceRow>* trace = nullptr);

}  // namespace wavecue::cueing
