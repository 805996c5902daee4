#pragma once
// Look-ahead limiter for ONE degree of freedom in discrete time: position, velocity,
// acceleration and jerk limits that hold for the EMITTED samples, as their differences at the
// cycle period T measure them. It shapes (chooses each cycle's acceleration from an admissible
// interval); it never clips a position, so it never produces an acceleration spike.
//
// DISCRETE STATE  after cycle k the axis has emitted x_k, and
//     v_k = (x_k - x_{k-1}) / T          first difference  ("velocity")
//     a_k = (v_k - v_{k-1}) / T          second difference ("acceleration")
//     j_k = (a_k - a_{k-1}) / T          third difference  ("jerk")
// The decision each cycle is a_k (call it α); then v_k = v_{k-1} + α·T, x_k = x_{k-1} + v_k·T.
// Limits: x_lo ≤ x_k ≤ x_hi, |v_k| ≤ V, |a_k| ≤ A, |j_k| ≤ J. Write d = J·T (the most a_k may
// move in one cycle).
//
// JERK AND ACCELERATION BOX  α ∈ [aL, aH] = [max(a_{k-1} - d, -A), min(a_{k-1} + d, A)].
// Nothing else is ever emitted, so |a_k| ≤ A and |j_k| ≤ J hold by construction.
//
// POSITION AND VELOCITY: THE BRAKING PLAN (stopping distance, v² ≤ 2·A·(x_max - x), made exact
// for the discrete, jerk-limited case). From a state (x, v) and a first acceleration α, the
// UPPER braking plan is the sequence
//     a_i = max(α - (i-1)·d, -B),   i = 1, 2, ...        (ramp down at full jerk, then hold -B)
// (if α < -B it ramps UP to -B instead: a_i = min(α + (i-1)·d, -B)), i.e. "brake at the
// braking deceleration B ≤ A, reached as fast as the jerk limit allows". B < A keeps the
// braking plans' leg accelerations inside the actuators' rating (safety_config.hpp) while the
// cue may still use the full A. Its velocities
//     v_i = v + T·Σ_{m≤i} a_m   are unimodal in i (a_i is non-increasing), and positions
//     x_i = x + T·Σ_{m≤i} v_m   rise while v_i > 0 and fall after.
// U(x, v, α) is true iff every sample of the plan has x_i ≤ x_hi and v_i ≤ V. Both peaks have
// closed forms (below), so U costs O(1): with n = ⌈(α + B)/d⌉ ramp steps (n = 0 if α = -B),
//     v_i = v + T·(i·α - d·i(i-1)/2)                                   i ≤ n
//     x_i = x + T·i·v + T²·(α·i(i+1)/2 - d·(i-1)i(i+1)/6)              i ≤ n
//     v_{n+j} = v_n - j·B·T,   x_{n+j} = x_n + T·(j·v_n - B·T·j(j+1)/2)   j ≥ 0
// (the ramp-up case has the same form with d → -d; all its a_i < 0, so its peak velocity is v_1).
// Peak velocity: at i = ⌈α/d⌉ (last positive a_i), or i = 1 if α ≤ 0. Peak position: at the
// last i with v_i > 0 — in the hold phase j* = ⌈v_n/(B·T)⌉ - 1 when v_n > 0, otherwise the
// larger root of the quadratic v_i = 0 in the ramp phase. The neighbours of each index found
// are evaluated too (max taken), so a rounding error in ⌈·⌉ can only make U more cautious.
// The LOWER plan and L(x, v, α) are the mirror image (x → -x, v → -v, α → -α, x_hi → -x_lo).
//
// THE CHOICE  α is admissible iff α ∈ [aL, aH] and U(x_{k-1}, v_{k-1}, α) and L(...). U is
// monotone (a larger α only raises every v_i and x_i of the plan), so the admissible set is an
// interval [l*, u*] ∩ [aL, aH]; the limiter takes the value of that interval nearest to the
// wanted acceleration (tracking law, below): it tests the wanted value (2 closed-form
// evaluations), and only when a side fails it bisects that side (12 steps, starting from the
// side's own braking value, which is known admissible).
//
// INVARIANCE (proof sketch) Suppose after cycle k-1 the state is "safe": the upper plan whose
// first sample is α_u = "a_{k-1} moved toward -B by at most d" satisfies U. Choosing α = α_u
// now emits exactly the first sample of that plan; the plan from the new state is the
// remainder of the same sequence (the rule "move a toward -B by at most d" is memoryless), so
// its peaks are maxima over a subset and U still holds. α_u lies in [aL, aH]. Hence α_u always
// satisfies U, α_l (toward +B) always satisfies L, and by monotonicity u* ≥ α_u, l* ≤ α_l. Both hold at once (l* ≤ u*) when one side's plan has room: the config check at load
// requires each plan's worst excursion E (from |v| = V, a = A toward the limit, computed by the
// same formulas) to be less than half the range, (x_hi - x_lo)/2 > E, so no state reachable
// under one plan can make the opposite plan fail. If floating-point rounding ever produced an
// empty interval (never seen in 10⁶-cycle property tests), the limiter takes the braking value of
// the side the axis is moving toward and counts a `conflicts` event. Every emitted sample is
// therefore inside [x_lo, x_hi] with |v| ≤ V, |a| ≤ A and |j| ≤ J, whatever the target does.
// The start state (x, 0, 0) with x inside the box is safe when V, A, J and the box pass the
// load check; `reset()` refuses to start outside the box.
//
// TRACKING LAW (what α is wanted; quality, not safety)
//   1. dead-beat: α₀ = ((x* - x)/T - v)/T lands exactly on the target this cycle. Taken when it
//      is inside [aL, aH] and admissible: a feasible cue passes through unchanged.
//   2. otherwise a cascaded time-optimal-like law: v_ref = v* + sgn(e)·√(2·A_t·|e|) clamped to
//      ±V (e = x* - x, v* the target's velocity, A_t = A/2), then
//      α = sgn(v_ref - v)·min(A, √(2·J_t·|v_ref - v|), |v_ref - v|/T) with J_t = J/2, which
//      brings v to v_ref with the acceleration back near zero instead of overshooting.
//   A "velocity only" mode (controlled stop) uses v_ref = 0 and ignores position.
//
// REAL TIME  header-only maths plus one .cpp; noexcept, no allocation, bounded loops (the
// bisection is 12 steps; everything else is closed form).

#include <cstdint>

namespace wavecue::safety {

/// Limits of one axis (SI: m, m/s, ... or rad, rad/s, ...). Valid iff lo < 0 < hi in the
/// sense lo < hi, and v_max, a_max, j_max > 0 (checked at config load).
struct AxisLimits {
  double x_lo = 0, x_hi = 0;  // position box
  double v_max = 0;           // |first difference| / T
  double a_max = 0;           // |second difference| / T²
  double j_max = 0;           // |third difference| / T³
  double b_max = 0;           // deceleration the braking plans assume (0 < b_max <= a_max)
};

/// Peaks of a braking plan (see header comment).
struct PlanPeak {
  double x = 0;  // largest position reached by the plan's samples (i ≥ 1)
  double v = 0;  // largest velocity reached by the plan's samples (i ≥ 1)
};

/// Peaks of the UPPER plan from (x, v) with first acceleration alpha, jerk step d = J·T,
/// braking deceleration b_max, period T. Closed form (header comment). Inputs must be finite.
PlanPeak upper_plan_peak(double x, double v, double alpha, double d, double b_max,
                         double T) noexcept;

/// Position of the upper plan's sample i (i = 0: x itself). Closed form.
double upper_plan_x(double x, double v, double alpha, double d, double b_max, double T,
                    double i) noexcept;
/// Upper bound on the number of samples until the upper plan's velocity is <= 0.
double upper_plan_stop_index(double v, double alpha, double d, double b_max, double T) noexcept;

/// Largest excursion x_peak - x of the upper plan from the worst start (v = V, a = A); the
/// config check requires it to be less than half of every box.
double worst_plan_excursion(const AxisLimits& lim, double T) noexcept;

class AxisLimiter {
 public:
  struct Stats {
    std::uint64_t shaped = 0;     // cycles where the wanted α was not admissible
    std::uint64_t conflicts = 0;  // cycles where [l*, u*] was empty (see invariance)
  };

  AxisLimiter() = default;
  /// Sets limits and period. Does not change the state.
  void configure(const AxisLimits& lim, double T) noexcept;
  /// Changes the position box only (e.g. widened for a park ramp). The caller must only
  /// widen, or narrow to a box the current state is safe in (`is_safe_in`).
  void set_box(double x_lo, double x_hi) noexcept;
  /// Starts at rest at x. Returns false (and does nothing) if x is not finite or not inside.
  bool reset(double x) noexcept;

  /// One cycle: chooses α for target x* with target velocity v_star (both finite; the caller
  /// validates). velocity_only = controlled stop (brake to v = 0, ignore position). Returns the
  /// emitted position.
  double step(double x_star, double v_star, bool velocity_only) noexcept;
  /// The admissible acceleration interval for this cycle (before step()).
  void admissible(double& lo, double& hi) noexcept;
  /// Emits a given acceleration (must come from the admissible interval of this cycle).
  double apply(double alpha) noexcept;
  /// What step() would choose, without emitting.
  double choose(double x_star, double v_star, bool velocity_only) noexcept;
  /// Braking acceleration toward v = 0 that is admissible this cycle (smooth stop law).
  double brake() noexcept;
  /// The braking plans' own next samples (admissible by invariance): move a toward -B
  /// (upper) or +B (lower) by at most J·T; plan_brake() picks the one against the motion.
  double up_brake() const noexcept;
  double down_brake() const noexcept;
  double plan_brake() const noexcept;
  /// Signed displacement from the state after emitting alpha to where the braking plan in the
  /// direction of motion stops (the leg-space look-ahead evaluates IK there).
  double stop_offset(double alpha) const noexcept;
  /// Signed displacement after i further samples of that braking plan (held at its stop).
  double path_offset(double alpha, double i) const noexcept;
  /// An upper bound on the samples that braking plan takes to stop.
  double stop_samples(double alpha) const noexcept;

  /// True if the state is inside the braking sets of a box [lo, hi] (both plans feasible).
  bool is_safe_in(double lo, double hi) const noexcept;
  bool upper_ok(double alpha) const noexcept;
  bool lower_ok(double alpha) const noexcept;

  double x() const noexcept { return x_; }
  double v() const noexcept { return v_; }
  double a() const noexcept { return a_; }
  const AxisLimits& limits() const noexcept { return lim_; }
  const Stats& stats() const noexcept { return stats_; }

 private:
  double clamp_admissible(double want) noexcept;

  AxisLimits lim_{};
  double T_ = 1e-3;
  double d_ = 0;  // J·T
  double x_ = 0, v_ = 0, a_ = 0;
  Stats stats_{};
};

}  // namespace wavecue::safety
