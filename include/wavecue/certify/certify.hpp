#pragma once
// Certification battery: runs scenario files (config/scenarios/*.yaml) faster than real time
// through cueing (classical washout) → kinematics → safety, with ideal drives answering, and
// measures every emitted setpoint of every cycle against the limits with the independent
// SetpointMonitor. Per scenario and per limit: limit, largest value reached, margin, pass/fail.
// Writes <report>/<scenario>.csv (every cycle), summary.json, report.md (docs/safety.md).
//
// Inputs (`input.kind`):
//   manoeuvre  a synthetic boat motion from cueing::make_manoeuvre (acceleration, braking,
//              turn, waves, surge_step, rest), through the washout
//   hostile    certify::Hostile (noise, NaN/inf bursts, bang-bang, steps, stale) straight to
//              the safety layer, seed given
//   sine       per-axis amplitude (SI) and frequency straight to the safety layer
//   steps      a list of poses, each held for hold_s
//   corpus     a libFuzzer input file (tests/fuzz/safety_fuzz.cpp format) replayed
// Faults (`faults:` list): stale, overrun, estop, feedback_lost, drive_fault, nan, each over a
// time window; `expect:` optionally names the fault that must latch and the final state.
//   physics    the boat model (config/boat/*.yaml) on a sea (config/sea/*.yaml or sea_state
//              0..6, 0 = calm) with wind, stepped at 1 ms, driven by a helm program:
//                manoeuvre  one of the library's autopilots (accel-0-25, brake-25-0, cruise-20,
//                           turn-15, buoy-circuit), run once with its helm recorded each step
//                           and replayed on a fresh model (start_s skips into the program)
//                table      rows {t_s, throttle, rudder_deg}, each held until the next
//                bang_bang  throttle (default 1) with the rudder switching +-full every period_s
//              Its MotionCue goes through the washout. A step the model refuses (NaN helm,
//              non-finite state, blow-up) gives no new cue: the sequence number stays, so the
//              safety layer sees stale input, never a NaN cue. Fault `helm_nan` injects that.

#include <cstdint>
#include <string>
#include <vector>

namespace wavecue::certify {

struct LimitRow {
  std::string quantity;  // e.g. "roll acceleration"
  std::string unit;
  double limit = 0;
  double peak = 0;       // largest value reached
  double margin = 0;     // limit - peak (>= 0 passes)
  bool pass = true;
};

struct ScenarioResult {
  std::string name, description, file, csv;
  std::uint64_t cycles = 0;
  double sim_s = 0, wall_s = 0;
  std::vector<LimitRow> rows;
  std::uint64_t violations = 0;
  std::string first_violation;
  std::string final_state, faults_seen;
  bool expectation_met = true;
  std::string expectation;
  bool pass = true;
  std::string input_kind;          // manoeuvre, physics, hostile, ...
  // physics input only
  std::string physics_desc;        // sea file, wind, helm program
  std::uint64_t physics_refused = 0;  // boat steps refused (NaN/blow-up): fed as stale input
  double replay_error_m = -1;      // largest |replayed - autopilot| position (manoeuvre helm)
  double boat_peak_speed_kn = 0, boat_peak_roll_deg = 0, boat_peak_pitch_deg = 0;
};

/// Runs every *.yaml in `scenarios_dir` (sorted), writes the report into `report_dir`.
/// Returns the results; throws config::ConfigError for a bad scenario file.
std::vector<ScenarioResult> run_battery(const std::string& scenarios_dir,
                                        const std::string& report_dir,
                                        const std::string& platform_file,
                                        const std::string& safety_file,
                                        const std::string& cueing_file);

}  // namespace wavecue::certify
