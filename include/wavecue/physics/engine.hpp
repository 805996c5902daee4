#pragma once
// Outboard engine, steering and propeller of the paper (Casas et al. 2012, eqs. 7-14).
//
//   tau_e    = f(w_e, T) = max(min(tau_full(w_e), a(|T|) * P_full / w_e), governor)  (7)
//              a(T) = T^n   air flow through the throttle as a fraction of wide-open flow
//              P_full = max over w of tau_full(w) * w (the full-throttle power peak)
//   The paper leaves the part-throttle form open. A pure multiple |T| * tau_full makes the
//   engine bistable at mid throttle with Table 2 (0.5 * 100 N m at 800 rpm < k1 + k2 w), so
//   the throttle is read as what it is on a spark-ignition engine: it limits the AIR FLOW
//   (mass per second). Torque is air per revolution, so at part throttle the torque is the
//   full-load torque where the engine cannot swallow more air (low rpm) and a power ceiling
//   a(T) P_full / w above. At T = 1 the ceiling is never below tau_full (P_full is the peak),
//   so full throttle is exactly Table 2. Uniqueness: tau_full - k1 - k2 w > 0 from 0 up to
//   the full-throttle equilibrium and a P/w - k1 - k2 w is strictly decreasing, so the net
//   torque changes sign once: ONE equilibrium for every throttle (tested on T = 0..1).
//   tau_n    = tau_e - k1 - k2*w_e - k3*dw_e                                      (8)
//   dw_e     = (tau_e - k1 - k2*w_e) / (I_e + k3)    (eqs. 8 + 10 solved for dw_e)  (10)
//   w_e     += dw_e * dt                                                          (9)
//   d        = steering(rudder)     (paper's (x, y) helix direction)              (11)
//   w_h      = C_r * w_e * gear     (gear = +1 forward, -1 reverse)               (12)
//   eta      = efficiency(|w_h|)                                                  (13)
//   F_prop   = -eta * |w_h| * C_a * d * gear * (reverse factor if gear < 0)       (14)
//   engine trim phi (an addition): F_prop is turned by phi about y_B, (F_x, F_y, 0) ->
//              (F_x cos phi, F_y, F_x sin phi): trimmed out (phi > 0) the thrust also pushes
//              the transom down, a bow-up moment F_x (|x_p| sin phi + z_p cos phi) about the CoM.
//
// Units: everything here is SI (rad/s, N m, kg m^2, N s/rad). Table 2 gives the tables in rpm;
// the loader converts. Which reading of Table 2's units was taken, and why, is in
// config/boat/brio620.yaml beside each value and in docs/physics.md ("Units").
//
// Paper direction d = (x, y): y is the (backward) thrust axis, x the lateral one. In B (FRD):
//   d_B = (d_y, d_x, 0)     so that d = (0, -1) gives thrust straight ahead (F = -...d) and a
//   positive rudder angle (d_x > 0) pushes the stern to port: the boat turns to starboard
//   (+yaw, FRD).
//
// Gears: |T| < neutral_band is neutral (no thrust; the engine idles). Braking: throttle < 0 engages reverse gear; the engine still turns forwards with torque
// |T| * tau_full, the propeller turns backwards and pushes astern with the forward efficiency
// times reverse_factor (a propeller is less efficient backwards). The helmsman brakes with
// full reverse until the boat is below 1 kn (maneuver.hpp).

#include "wavecue/core/piecewise_linear.hpp"

#include <Eigen/Core>

namespace wavecue::physics {

struct EngineParams {
  PiecewiseLinear torque_full_N_m;   // x: engine speed rad/s -> full-throttle torque, N m
  double k1_N_m = 20.0;              // constant friction (acts against rotation)
  double k2_N_m_s_rad = 0.5;         // speed friction, N m per rad/s
  double k3_kg_m2 = 0.0159;          // acceleration friction (adds to the inertia)
  double inertia_kg_m2 = 2.94;       // rotor + propeller inertia seen at the crankshaft
  double idle_rad_s = 83.8;          // governor holds this at zero throttle (800 rpm)
  double idle_gain_N_m_s_rad = 5.0;  // governor gain (torque per rad/s below idle)
  double max_rad_s = 680.0;          // rev limiter: no torque above this
  double throttle_flow_exponent = 2.0;  // n in a(T) = T^n (throttle plate: progressive)
  double full_power_W = 0.0;         // P_full; <= 0: derived from torque_full_N_m on use
  PiecewiseLinear steer_x;           // rudder rad -> paper's lateral component d_x
  PiecewiseLinear steer_y;           // rudder rad -> paper's axial component d_y (-1)
  double max_rudder_rad = 1.0472;    // helm clamp (the table's range)
  PiecewiseLinear efficiency;        // x: helix speed rad/s -> eta
  double differential_ratio = 1.0;   // C_r
  double advance_N_s_rad = 18.14;    // C_a, thrust per rad/s of helix speed
  double reverse_factor = 0.6;       // thrust factor in reverse gear
  double neutral_band = 0.02;        // |T| below this: gear in neutral, no thrust
  double thrust_trim_rad = 0.0;      // engine trim phi: thrust line tilted from +x_B to +z_B
};

/// dw_e/dt for engine speed w (rad/s) at throttle T in [-1, 1]. noexcept, branch-light.
double engine_accel(const EngineParams& p, double w_rad_s, double throttle) noexcept;

/// Engine torque (7) before friction: |T| tau_full(w) plus the idle governor, 0 above max.
double engine_torque(const EngineParams& p, double w_rad_s, double throttle) noexcept;

/// Propeller force in B (14) for engine speed w and helm (throttle sign = gear).
Eigen::Vector3d propeller_force_B(const EngineParams& p, double w_rad_s, double throttle,
                                  double rudder_rad) noexcept;

/// P_full = max over [0, max_rad_s] of tau_full(w) w, exact per segment (load time).
double engine_full_power_W(const EngineParams& p) noexcept;

/// The engine speed where engine_accel() = 0 at throttle T (bisection, for tests/docs).
double engine_equilibrium_rad_s(const EngineParams& p, double throttle) noexcept;

}  // namespace wavecue::physics
