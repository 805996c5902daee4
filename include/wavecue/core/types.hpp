#pragma once
// Plain data handed between subsystems (physics -> cueing -> kinematics -> safety -> CAN).
// Trivially copyable, fixed size, so they can cross threads through seqlocks and rings.
// Frames and units: include/wavecue/core/conventions.hpp.

#include <array>
#include <cstdint>
#include <type_traits>

#include "wavecue/core/conventions.hpp"

namespace wavecue {

/// What the physics model hands to the motion cueing each step: the motion at the driver's
/// head H, in H's own (FRD) axes. f = a - g, so at rest f_H_H = (0, 0, -g).
struct MotionCue {
  time_ns t = 0;                                 // sim time of this sample
  std::array<double, 3> f_H_H{0.0, 0.0, -kGravity_m_s2};  // specific force, m/s^2
  std::array<double, 3> w_WH_H{};                // angular velocity of H in W, in H, rad/s
  std::array<double, 3> alpha_WH_H{};            // angular acceleration, rad/s^2 (may be 0)
  std::array<double, 4> q_WH{1.0, 0.0, 0.0, 0.0};  // attitude of H in W (w, x, y, z), for logs
};

/// A platform pose as a displacement from the neutral (home) pose of P in F:
/// x surge, y sway, z heave (m, FRD: +z is DOWN), roll, pitch, yaw (rad, ZYX Euler).
/// Table 1 limits apply to these six numbers directly.
struct PlatformPose {
  double x_m = 0, y_m = 0, z_m = 0;
  double roll_rad = 0, pitch_rad = 0, yaw_rad = 0;
  std::array<double, 6> as_array() const { return {x_m, y_m, z_m, roll_rad, pitch_rad, yaw_rad}; }
  static PlatformPose from_array(const std::array<double, 6>& a) {
    return {a[0], a[1], a[2], a[3], a[4], a[5]};
  }
};

inline constexpr int kLegCount = 6;
/// Leg lengths, joint centre to joint centre, m. Index i = leg i (numbering: kinematics docs).
using LegLengths = std::array<double, kLegCount>;

static_assert(std::is_trivially_copyable_v<MotionCue>);
static_assert(std::is_trivially_copyable_v<PlatformPose>);

}  // namespace wavecue
