#pragma once
// Manoeuvres of the paper (section 4) driven by a simple helmsman autopilot, faster than real
// time. Used by `wavecue maneuver` and reusable by the certification runs.
//
// Helmsman (noexcept, no allocation):
//   heading:  rudder = clamp(Kp_h * wrap(psi_ref - psi) - Kd_h * r, +-max_rudder)
//             (positive rudder turns to starboard, i.e. increases psi)
//   speed:    throttle = clamp(Kp_v e + Ki_v int(e), lo, hi), e = v_ref - u (kn), anti-windup
//             by clamping the integral; lo = -1 allows braking with reverse gear.
//   path:     the circuit is a polyline; on segment a -> b the reference heading is
//             psi_ref = psi_ab - atan(e / L)   (e cross-track error, + to starboard of the
//             path; lookahead L = 20 m), and the next segment is taken kTurnRadius tan(|dpsi|/2)
//             before the corner (R = 30 m: the tangent point of the turn), so the boat neither
//             overshoots a corner nor cuts it.
// Manoeuvres (figures in the JSON line of the CLI):
//   float        settle 30 s at neutral: draft_m (keel below the surface at the transom),
//                trim_deg (+ bow up), heel_deg
//   accel-0-25   from the float state (20 s), full throttle: time_to_25kn_s, distance_m,
//                max_trim_deg (bow up on the way over the hump)
//   brake-25-0   hold 25 kn 25 s, then full reverse until < 1 kn: stop_time_s, stop_distance_m
//   cruise-20    hold 20 kn 30 s, average the next 15 s: mean_speed_kn, rpm, throttle
//   turn-15      hold 15 kn 25 s, then full starboard rudder at that throttle for 360 deg:
//                turn_diameter_m (circle fitted to the 90..360 deg part), time_360_s,
//                roll_deg (mean over that part, + starboard down = into the turn)
//   top-speed    full throttle until the 5 s mean speed changes < 0.05 kn (20..60 s); that
//                window's means: top_speed_kn, rpm, trim_deg
//   buoy-circuit the paper's section 4.2: two lines of 20 buoys (y = -10 and +10 m, x = 0, 30
//                .. 570 m). From rest at (-60, 0): up the middle accelerating to 25 kn and
//                cruising; 180 deg turn to starboard round the north end (35 m circle, 15 kn);
//                zig-zag south across both lines at 15 kn, corners at y = +-15 m every 90 m
//                (x = 540, 450, .., 0) so that every crossing of a line is at the middle of a
//                gap between two buoys; 180 deg turn to port round the south end; north up the
//                middle accelerating to 28 kn, cruising at 20 kn and braking with full reverse
//                (rudder straight) from 40 m before x = 450 m to a stop inside the lines.
//                Figures: duration_s, buoys_passed (abreast within 25 m), collisions (abreast
//                within 1.5 m), max_roll_deg, max_pitch_deg, zigzag_max_abs_y_m (how far the
//                zig-zag swings out; its corners are at 15 m, the lines at 10 m).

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
