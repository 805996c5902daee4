#pragma once
// The safety layer: the last stage before any setpoint reaches the legs. Whatever the cue is
// (NaN, ±inf, huge steps, stale, absent, adversarial) the setpoints it emits satisfy, every
// cycle of an enabled span, the limits of SafetyConfig in pose space (six AxisLimiters: box,
// velocity, acceleration, jerk, as differences of the emitted samples) and in leg space
// (stroke with margin, leg speed, leg acceleration, and the workspace check). Depends on
// kinematics, config and core only — no physics, no cueing.
//
// ONE CYCLE  step(in):
//   1. clock / overrun / feedback / drive-fault / e-stop watchdogs  -> may latch faults
//   2. the state machine picks the pose target: cue (ENGAGED), quintic ramp (ENGAGING,
//      PARKING, park after a fault), controlled stop (velocity only), or hold
//   3. pose space: each axis chooses its acceleration from its admissible interval
//      (axis_limiter.hpp) -> candidate accelerations α_c (6)
//   4. leg space: legs l = IK(pose(α)); accepted if G(α): stroke within [leg_lo, leg_hi],
//      |l̇| ≤ Ls, |l̈| ≤ La - r (differences at T; r = the leg acceleration one pose jerk step
//      can add, kept in reserve for the brake that may follow), and the look-ahead:
//        - IK(q_stop) within the stroke, where q_stop is the pose at which every axis's
//          braking plan (axis_limiter.hpp) started from the candidate state comes to rest;
//        - |l̇ + J(q)·δq̇| ≤ Ls with δq̇_d = α_d·|α_d|/(2 J_d) + α_d·T/2, the velocity each axis
//          still gains while its acceleration ramps out at full jerk;
//      and the workspace check (cones, clearance). If G(α_c) fails, the step is scaled:
//      α(s) = β + s·(α_c - β), where β (6) is each axis's braking-plan sample (plan_brake()).
//      The braking plans are time-consistent, so q_stop of β is the q_stop already accepted
//      the cycle before: the stroke look-ahead passes for β by construction. Each axis's admissible set is an interval, so every α(s), s ∈ [0, 1],
//      keeps all pose-space guarantees; s is the largest passing value of a 10-step bisection.
//      If G(β) fails, the smooth stop β₂ (AxisLimiter::brake()) is tried the same way. If
//      neither meets the look-ahead but one meets every leg limit for THIS sample, it is emitted
//      and counted (leg_lookahead_misses). Only if neither meets the limits is β emitted
//      (pose-space safe), counted, and the LEG_ENVELOPE fault latched (controlled stop).
//      What is proved: pose space (axis_limiter.hpp). What is checked, not proved: that the
//      brake β never needs more leg stroke than the look-ahead kept free; the property test,
//      the fuzzer and the certification battery measure it (docs/safety.md).
//   COST BOUND  G costs at most 9 IK (sample, stop point, 7 path points), one Jacobian product
//   and one cheap workspace check (Stewart::check(.., CheckLevel::kFast): stroke, cones,
//   clearance from the IK's own leg vectors — no condition number). A cycle evaluates G at most
//   3 + 10 = 13 times (α_c, β, β₂, 10 bisection steps), so the worst case is ≤ 13× a feasible
//   cycle's leg-space work (measured ~6× the feasible cycle, docs/safety.md); κ is evaluated on the emitted pose every 8th cycle (monitored and
//   counted, not a rejection reason: the Table 1 box is far from singular).
//   5. watchdogs that compare the command with the drives' feedback (following error, FK)
//   6. output: leg setpoints, pose, state, drive command, latched faults.
//
// STATES  OFF → SETTLED (feedback valid, platform at the settled pose) → ENGAGING (quintic
// ramp settled → neutral) → ENGAGED (follows the cue) → PARKING (controlled stop, quintic ramp
// back) → SETTLED. FAULT: controlled stop, then park (or, for drive faults, stop and disable).
// ESTOP (IEC 60204-1 stop category 1): controlled stop within the limits, then disable.
// OFF + park: parks from wherever FK of the actual legs says the platform is.
//
// TIME is passed in (`now`); the layer never reads a clock. No allocation, exception or lock
// in step()/command() (both noexcept); the object is built once at start-up.

#include <array>
#include <cstdint>

#include "wavecue/core/types.hpp"
#include "wavecue/kinematics/stewart.hpp"
#include "wavecue/safety/axis_limiter.hpp"
#include "wavecue/safety/safety_config.hpp"

namespace wavecue::safety {

enum class SafetyState : std::uint8_t {
  kOff = 0,    // drives disabled, nothing commanded
  kSettled,    // parked on the settled pose, drives holding
  kEngaging,   // ramp settled -> neutral
  kEngaged,    // following the cue
  kParking,    // controlled stop, then ramp -> settled
  kFault,      // latched fault: controlled stop, then park (or disable)
  kEstop,      // category-1 stop, then drives disabled
};
const char* to_string(SafetyState s) noexcept;

/// What the drives must do this cycle (CiA 402 mapping in docs/safety.md; the CAN layer turns it
/// into controlwords).
enum class DriveCommand : std::uint8_t {
  kDisable = 0,  // disable voltage/operation (brakes engage); setpoints ignored
  kHold,         // enabled, hold the given setpoints (they are constant)
  kEnable,       // enabled, follow the setpoints (cyclic synchronous position)
  kQuickStop,    // drive-side quick stop (we cannot trust or see the drives any more)
};
const char* to_string(DriveCommand c) noexcept;

/// Faults, in increasing severity (the value is the severity order). Bit i of a mask = fault i.
enum class Fault : std::uint8_t {
  kStaleInput = 0,     // no new valid cue for stale_cycles while ENGAGED      -> stop, park
  kOverrun,            // > overrun_max late/overrun cycles in the window         -> stop, park
  kLegEnvelope,        // leg-space fallback could not meet the leg limits        -> stop, park
  kFkMismatch,         // FK(actual legs) differs from the command                -> stop, disable
  kFollowingError,     // actual legs differ from the (delayed) command           -> stop, disable
  kFeedbackLost,       // no drive feedback for feedback_lost_cycles              -> quick stop
  kDriveFault,         // a drive reports a fault (drive_fault_mask != 0)         -> quick stop
  kInternal,           // non-finite internal state, clock going backwards        -> quick stop
  kCount
};
inline constexpr int kFaultCount = static_cast<int>(Fault::kCount);
const char* to_string(Fault f) noexcept;
constexpr std::uint32_t fault_bit(Fault f) { return 1u << static_cast<unsigned>(f); }

/// How a fault is reacted to (worst latched fault decides).
enum class Reaction : std::uint8_t { kStopPark = 0, kStopDisable, kQuickStop };
Reaction reaction_of(Fault f) noexcept;

enum class OperatorCommand : std::uint8_t { kEngage = 0, kPark, kEstop, kReset };
const char* to_string(OperatorCommand c) noexcept;

struct SafetyInput {
  time_ns now = 0;                   // this cycle's time (monotonic)
  PlatformPose cue{};                // wanted pose (displacement from home); anything allowed
  std::uint64_t cue_seq = 0;         // increments when `cue` is new
  bool have_feedback = false;        // drives' position feedback received this cycle
  LegLengths leg_actual_m{};         // actual leg lengths (valid if have_feedback)
  std::uint32_t drive_fault_mask = 0;  // bit i: drive i reports a fault
  bool overrun = false;              // the previous cycle overran its budget
  bool estop_input = false;          // hardware e-stop chain open (level, not edge)
};

struct FaultRecord {
  bool latched = false;
  time_ns time = 0;        // when it latched
  std::uint32_t detail = 0;  // e.g. leg index mask, count
};

struct SafetyOutput {
  time_ns now = 0;
  std::uint64_t cycle = 0;
  SafetyState state = SafetyState::kOff;
  DriveCommand drive = DriveCommand::kDisable;
  LegLengths legs_m{};                 // leg setpoints
  PlatformPose pose{};                 // pose setpoint (displacement from home)
  std::uint32_t latched_faults = 0;    // fault_bit() mask
  Fault worst_fault = Fault::kCount;   // most severe latched (kCount if none)
  std::array<FaultRecord, kFaultCount> faults{};
  bool stopping = false;               // controlled stop in progress
  bool span_start = false;             // first enabled cycle after disabled: differences restart
  bool shaped = false;                 // the cue was not passed through unchanged
  bool leg_scaled = false;             // leg-space scaling was active this cycle
  std::uint32_t overruns_in_window = 0;
  double condition_number = 0;         // κ of the emitted pose, refreshed every 8th cycle
};

struct SafetyCounters {
  std::uint64_t cycles = 0;
  std::uint64_t shaped_cycles = 0;
  std::uint64_t leg_scaled_cycles = 0;
  std::uint64_t leg_lookahead_misses = 0;   // fallback met the limits but not the look-ahead
  std::uint64_t leg_fallback_failures = 0;  // no fallback met the leg limits (LEG_ENVELOPE)
  std::uint64_t limiter_conflicts = 0;
  std::uint64_t invalid_cues = 0;
  std::uint64_t fk_checks = 0;
  std::uint64_t fk_failures = 0;
  std::uint64_t refused_commands = 0;
  std::uint64_t condition_checks = 0;       // κ evaluations on the emitted pose
  std::uint64_t condition_exceeded = 0;     // of which κ > condition_max (monitored, counted)
};

class SafetyLayer {
 public:
  /// Builds once at start-up (may allocate). `kin` must outlive the layer.
  SafetyLayer(const SafetyConfig& cfg, const kinematics::Stewart& kin);

  /// One cycle. Never throws, never allocates.
  const SafetyOutput& step(const SafetyInput& in) noexcept;
  /// Operator command. The state changes at once (state() shows it); the motion it starts
  /// happens in the following step() calls. Call from the thread that calls step(). Returns
  /// false and sets *why (a static string) if it is not valid in the current state, and then
  /// changes nothing. `estop` is never refused.
  bool command(OperatorCommand c, time_ns now, const char** why) noexcept;

  const SafetyOutput& output() const noexcept { return out_; }
  const SafetyCounters& counters() const noexcept { return counters_; }
  const SafetyConfig& config() const noexcept { return cfg_; }
  SafetyState state() const noexcept { return state_; }
  /// Pose-space velocity / acceleration of the emitted setpoints (differences), for logs.
  std::array<double, kDofCount> velocity() const noexcept;
  std::array<double, kDofCount> acceleration() const noexcept;

 private:
  enum class Motion : std::uint8_t { kHold, kTrack, kStop, kRamp };

  void latch(Fault f, time_ns now, std::uint32_t detail) noexcept;
  bool cause_present(Fault f) const noexcept;
  void enter(SafetyState s) noexcept;
  void start_ramp(const PlatformPose& goal) noexcept;
  bool stopped() const noexcept;
  // 0: this sample breaks a leg limit; 1: it meets them, the look-ahead does not; 2: all met.
  int legs_ok(const std::array<double, kDofCount>& alpha, LegLengths& legs, PlatformPose& pose,
              bool fallback) const noexcept;
  void limit_and_emit(const std::array<double, kDofCount>& x_star,
                      const std::array<double, kDofCount>& v_star, bool velocity_only) noexcept;
  void hold_emit() noexcept;
  void watch_feedback(const SafetyInput& in) noexcept;
  void reinit_from(const PlatformPose& p) noexcept;
  void set_table1_box() noexcept;
  void set_extended_box() noexcept;

  SafetyConfig cfg_;
  const kinematics::Stewart& kin_;
  double T_;
  double t_ramp_s_;  // longest pose-brake jerk ramp
  double leg_acc_reserve_ = 0;  // leg acceleration one pose jerk step can add

  SafetyState state_ = SafetyState::kOff;
  std::array<AxisLimiter, kDofCount> ax_{};
  bool extended_box_ = false;
  bool span_pending_ = false;   // command(park) from OFF restarted the limiter
  bool stop_done_ = false;      // controlled stop finished (FAULT/ESTOP/PARKING)
  bool parked_ = false;         // FAULT: park ramp finished

  // Pending operator command (set by command(), consumed by step()).
  bool pending_ = false;
  OperatorCommand pending_cmd_ = OperatorCommand::kEngage;

  // Cue tracking.
  std::uint64_t last_seq_ = 0;
  bool have_seq_ = false;
  int cycles_since_cue_ = 0;
  std::array<double, kDofCount> cue_{};       // last valid cue (clamped to the box)
  std::array<double, kDofCount> cue_prev_{};
  bool cue_valid_ = false, cue_prev_valid_ = false;

  // Ramp (quintic) state.
  std::array<double, kDofCount> ramp_from_{}, ramp_to_{};
  double ramp_duration_s_ = 0;
  std::int64_t ramp_cycle_ = 0;
  bool ramp_done_ = false;

  // Leg space.
  LegLengths legs_{}, legs_prev_{};       // emitted legs at k-1, k-2
  bool legs_valid_ = false;
  std::array<LegLengths, kHistory> cmd_hist_{};  // emitted legs, ring
  std::array<PlatformPose, kHistory> pose_hist_{};
  std::int64_t hist_count_ = 0;

  // Watchdogs.
  time_ns last_now_ = 0;
  bool have_now_ = false;
  std::array<std::uint64_t, 64> overrun_bits_{};  // ring of up to 4096 cycles
  std::uint32_t overrun_count_ = 0;
  int no_feedback_cycles_ = 0;
  int follow_cycles_ = 0;
  bool follow_now_ = false;
  int fk_mismatch_ = 0;
  bool fk_now_bad_ = false;
  PlatformPose fk_guess_{};
  bool estop_input_ = false;
  std::uint32_t drive_fault_mask_ = 0;
  bool have_feedback_ = false;
  LegLengths leg_actual_{};

  SafetyOutput out_{};
  SafetyCounters counters_{};
};

}  // namespace wavecue::safety
