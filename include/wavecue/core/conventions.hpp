#pragma once
// wavecue conventions — the one place they are written down in code (docs/conventions.md
// says the same in prose). Every subsystem follows them; nothing redefines them.
//
// UNITS   SI everywhere inside the code: m, s, kg, N, rad, rad/s. Degrees and rpm appear only
//         at the edges (config keys named *_deg, *_rpm; CLI output) and are converted there.
//         Config keys carry their unit in the name: density_kg_m3, stroke_m, max_accel_deg_s2.
//
// FRAMES  (marine practice, right-handed, z down)
//   W  world, NED: x north, y east, z down. The calm sea surface is z = 0; wave height
//      eta(x,y,t) is positive UP, so the surface is at z = -eta.
//   B  boat body, FRD: x forward, y starboard, z down; origin at the hull's reference point
//      (centre of the transom at the keel line, see physics docs); attitude R_WB.
//   H  driver's head, FRD, fixed in B at p_BH (config).
//   F  platform base (fixed), FRD: origin at the centre of the base joint circle.
//   P  moving platform, FRD: origin at the centre of the platform joint circle.
//   Euler angles, where used (platform poses, CLI, reports): roll phi about x, pitch theta
//   about y, yaw psi about z, composed R = Rz(psi) * Ry(theta) * Rx(phi) (ZYX, as Fossen).
//   Positive pitch = bow up; positive roll = starboard side down; positive yaw = turn to
//   starboard. Internally attitude is a unit quaternion (no gimbal lock).
//
// NAMES   monogram notation as in Drake: p_WB (position of B's origin in W, expressed in W),
//         R_WB (rotation B->W), v_WB_B (velocity of B in W, expressed in B), w_WB_B (angular
//         velocity), a_WB_W, f_H_H (specific force at H expressed in H).
//
// TIME    integer nanoseconds (time_ns) on CLOCK_MONOTONIC or a fake clock passed in; every
//         per-cycle function takes `now` as an argument and never reads a clock itself.
//
// SPECIFIC FORCE  f = a - g (what an accelerometer reads). In NED g = (0, 0, +9.80665), so a
//         body at rest reads f = (0, 0, -g): "pushed up" by its seat.

#include <cstdint>
#include <numbers>

namespace wavecue {

using time_ns = std::int64_t;

inline constexpr time_ns kNsPerUs = 1'000;
inline constexpr time_ns kNsPerMs = 1'000'000;
inline constexpr time_ns kNsPerS = 1'000'000'000;

/// Seconds (double) from nanoseconds; only for maths on durations, never to store time.
constexpr double to_seconds(time_ns t) { return static_cast<double>(t) * 1e-9; }
constexpr time_ns from_seconds(double s) { return static_cast<time_ns>(s * 1e9); }

inline constexpr double kGravity_m_s2 = 9.80665;       // standard gravity (ISO 80000-3)
inline constexpr double kWaterDensity_kg_m3 = 1025.0;  // sea water
inline constexpr double kAirDensity_kg_m3 = 1.225;     // ISA sea level
inline constexpr double kKnot_m_s = 1852.0 / 3600.0;

constexpr double deg_to_rad(double d) { return d * std::numbers::pi / 180.0; }
constexpr double rad_to_deg(double r) { return r * 180.0 / std::numbers::pi; }
constexpr double rpm_to_rad_s(double rpm) { return rpm * 2.0 * std::numbers::pi / 60.0; }
constexpr double rad_s_to_rpm(double w) { return w * 60.0 / (2.0 * std::numbers::pi); }

}  // namespace wavecue
