#pragma once
// Manoeuvres of the paper (section 4) driven by a simple helmsman autopilot, faster than real
// time. Used by `wavecue maneuver` and reusable by the certification runs.
//
// Helmsman (noexcept, no allocation):
//   heading:  rudder = clamp(Kp_h * wrap(psi_ref - psi) - Kd_h * r, +-max_rudder)
//             (positive rudder turns to starboard, i.e. increases psi)
//   speed:    throttle = clamp(Kp_v e + Ki_v int(e), lo, hi), e = v_ref - u (kn), anti-windup
//             by clamping the integral; lo = -1 allows braking with reverse gear.
//   waypoints: line-of-sight, psi_ref = atan2(dy, dx) to the next waypoint; a waypoint is
//             reached within `radius_m` or once passed along the leg.
// Manoeuvres (figures in the JSON line of the CLI):
//   float        settle 30 s at neutral: draft_m (keel below the surface at the transom),
//                trim_deg (+ bow up), heel_deg
//   accel-0-25   from the float state, full throttle: time_to_25kn_s, distance_m
//   brake-25-0   hold 25 kn, then full reverse until < 1 kn: stop_time_s, stop_distance_m
//   cruise-20    hold 20 kn 40 s, average the last 20 s: mean_speed_kn, rpm, throttle
//   turn-15      hold 15 kn, then full starboard rudder at that throttle for 360 deg:
//                turn_diameter_m (circle fitted to the 90..360 deg part), time_360_s, roll_deg
//   top-speed    full throttle 60 s, last 5 s averaged: top_speed_kn, rpm, trim_deg
//   buoy-circuit two lines of 20 buoys (y = -10 and +10 m, x = 0, 30 .. 570 m): up the middle
//                accelerating and cruising, 180 deg turn round the north end, zig-zag across
//                the lines going south, 180 deg turn round the south end, up the middle again
//                braking to a stop inside: duration_s, buoys_passed, max_roll_deg, max_pitch_deg

#include <string>
#include <utility>
#include <vector>

#include "wavecue/physics/boat.hpp"

namespace wavecue::physics {

struct HelmsmanGains {
  double kp_heading = 1.2;       // rad rudder per rad heading error
  double kd_heading = 0.6;       // rad rudder per rad/s yaw rate
  double kp_speed = 0.08;        // throttle per kn
  double ki_speed = 0.04;        // throttle per kn s
  double max_rudder_rad = 1.0472;
};

class Helmsman {
 public:
  explicit Helmsman(HelmsmanGains g = {}) noexcept : g_(g) {}
  /// Rudder for a heading reference.
  double rudder_for_heading(const BoatState& s, double psi_ref_rad) const noexcept;
  /// Throttle for a speed reference (kn), integrating over dt. lo/hi bound the throttle.
  double throttle_for_speed(const BoatState& s, double v_ref_kn, double dt_s, double lo = -1.0,
                            double hi = 1.0) noexcept;
  void reset() noexcept { integral_ = 0.0; }

 private:
  HelmsmanGains g_;
  double integral_ = 0.0;
};

/// One recorded row (every record_period of sim time).
struct ManeuverSample {
  double t_s, x_m, y_m, heading_deg, speed_kn, rpm, roll_deg, pitch_deg, heave_m, throttle,
      rudder_deg;
};

struct ManeuverResult {
  std::string name;
  std::vector<ManeuverSample> samples;
  std::vector<std::pair<std::string, double>> figures;  // the JSON keys of the manoeuvre
  std::vector<std::pair<double, double>> buoys;         // (x, y) for the plot (circuit only)
  bool completed = true;        // false: the target (25 kn, stop, 360 deg) was not reached
  std::string note;             // why not, or what happened (refused steps)
  double figure(const std::string& key) const;  // NaN when absent
};

struct ManeuverOptions {
  double record_period_s = 0.02;
  time_ns dt = kNsPerMs;
  HelmsmanGains gains{};
};

/// Names accepted by run_maneuver().
const std::vector<std::string>& maneuver_names();
/// Runs the manoeuvre on `boat` (reset first). Throws std::invalid_argument on an unknown name.
ManeuverResult run_maneuver(const std::string& name, BoatModel& boat,
                            const ManeuverOptions& opt = {});

}  // namespace wavecue::physics

namespace wavecue::physics {
/// The source tree this library was built from (for config/ and scripts/); the environment
/// variable WAVECUE_SOURCE_DIR overrides it.
std::string source_dir();
/// Writes the samples as CSV (header: time_s,x_m,y_m,heading_deg,speed_kn,rpm,roll_deg,
/// pitch_deg,heave_m,throttle,rudder_deg). Throws std::runtime_error if the file fails.
void write_maneuver_csv(const ManeuverResult& r, const std::string& path);
}  // namespace wavecue::physics
