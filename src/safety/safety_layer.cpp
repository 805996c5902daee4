// The safety layer's cycle and state machine. Design and maths: safety_layer.hpp,
// axis_limiter.hpp; states and faults: docs/safety.md.
#include "wavecue/safety/safety_layer.hpp"

#include <algorithm>
#include <cmath>

namespace wavecue::safety {

const char* to_string(SafetyState s) noexcept {
  switch (s) {
    case SafetyState::kOff: return "OFF";
    case SafetyState::kSettled: return "SETTLED";
    case SafetyState::kEngaging: return "ENGAGING";
    case SafetyState::kEngaged: return "ENGAGED";
    case SafetyState::kParking: return "PARKING";
    case SafetyState::kFault: return "FAULT";
    case SafetyState::kEstop: return "ESTOP";
  }
  return "?";
}

const char* to_string(DriveCommand c) noexcept {
  switch (c) {
    case DriveCommand::kDisable: return "disable";
    case DriveCommand::kHold: return "hold";
    case DriveCommand::kEnable: return "enable";
    case DriveCommand::kQuickStop: return "quick_stop";
  }
  return "?";
}

const char* to_string(Fault f) noexcept {
  switch (f) {
    case Fault::kStaleInput: return "stale_input";
    case Fault::kOverrun: return "overrun";
    case Fault::kLegEnvelope: return "leg_envelope";
    case Fault::kFkMismatch: return "fk_mismatch";
    case Fault::kFollowingError: return "following_error";
    case Fault::kFeedbackLost: return "feedback_lost";
    case Fault::kDriveFault: return "drive_fault";
    case Fault::kInternal: return "internal";
    case Fault::kCount: break;
  }
  return "none";
}

const char* to_string(OperatorCommand c) noexcept {
  switch (c) {
    case OperatorCommand::kEngage: return "engage";
    case OperatorCommand::kPark: return "park";
    case OperatorCommand::kEstop: return "estop";
    case OperatorCommand::kReset: return "reset";
  }
  return "?";
}

Reaction reaction_of(Fault f) noexcept {
  switch (f) {
    case Fault::kStaleInput:
    case Fault::kOverrun:
    case Fault::kLegEnvelope: return Reaction::kStopPark;
    case Fault::kFkMismatch:
    case Fault::kFollowingError: return Reaction::kStopDisable;
    default: return Reaction::kQuickStop;
  }
}

namespace {
constexpr double kLookaheadMargin_m = 0.002;
constexpr double kPathCheckBand_m = 0.03;  // check the braking path when a leg is this near an end
constexpr int kPathPoints = 8;
// Bisection steps of the leg-space scaling: s to 1/1024 of the step alpha - beta. Bounds a
// cycle to 3 + kScaleSteps evaluations of G (header). 6 steps was tried: in the shaping
// benchmark the coarser s left states from which neither fallback met the leg limits
// (6 LEG_ENVELOPE fallback failures in ~10^5 cycles), so 10 stays until that is understood.
constexpr int kScaleSteps = 10;
// The condition number (a 6x6 eigen solve, ~2.4 us) is evaluated on the emitted pose once every
// kConditionEvery cycles: it changes slowly (the pose moves < 1 mm and a few mrad in 8 ms at the
// velocity limits) and is not a reason to reject a step (the Table 1 box is far from singular).
constexpr std::uint64_t kConditionEvery = 8;
// Leg speed kept in reserve by the look-ahead: with the pose velocities falling, a leg's speed
// can still grow a little while the Jacobian turns along the braking path (measured < 1.5 %).
constexpr double kLookaheadSpeedReserve = 0.03;
inline bool finite6(const PlatformPose& p) noexcept {
  return std::isfinite(p.x_m) && std::isfinite(p.y_m) && std::isfinite(p.z_m) &&
         std::isfinite(p.roll_rad) && std::isfinite(p.pitch_rad) && std::isfinite(p.yaw_rad);
}
inline bool finite_legs(const LegLengths& l) noexcept {
  for (double v : l)
    if (!std::isfinite(v)) return false;
  return true;
}
}  // namespace

SafetyLayer::SafetyLayer(const SafetyConfig& cfg, const kinematics::Stewart& kin)
    : cfg_(cfg), kin_(kin), T_(to_seconds(cfg.period_ns)), t_ramp_s_(0.0) {
  for (int i = 0; i < kDofCount; ++i) {
    ax_[i].configure(cfg_.axis[i], T_);
    t_ramp_s_ = std::max(t_ramp_s_, 2.0 * cfg_.axis[i].a_max / cfg_.axis[i].j_max);
  }
  // Leg acceleration one pose jerk step can add: max_i sum_j |dl_i/dq_j| J_j T at home,
  // times 1.5 for the rest of the workspace.
  {
    std::array<double, kLegCount> sum{};
    for (int j = 0; j < kDofCount; ++j) {
      std::array<double, kDofCount> e{};
      e[j] = cfg_.axis[j].j_max * T_;
      const LegLengths c = kin_.leg_rates(PlatformPose{}, PlatformPose::from_array(e));
      for (int i = 0; i < kLegCount; ++i) sum[i] += std::fabs(c[i]);
    }
    leg_acc_reserve_ = 1.5 * *std::max_element(sum.begin(), sum.end());
  }
  reinit_from(cfg_.settled);
  out_.legs_m = legs_;
  out_.pose = cfg_.settled;
}

std::array<double, kDofCount> SafetyLayer::velocity() const noexcept {
  std::array<double, kDofCount> v{};
  for (int i = 0; i < kDofCount; ++i) v[i] = ax_[i].v();
  return v;
}
std::array<double, kDofCount> SafetyLayer::acceleration() const noexcept {
  std::array<double, kDofCount> a{};
  for (int i = 0; i < kDofCount; ++i) a[i] = ax_[i].a();
  return a;
}

void SafetyLayer::set_table1_box() noexcept {
  for (int i = 0; i < kDofCount; ++i) ax_[i].set_box(cfg_.axis[i].x_lo, cfg_.axis[i].x_hi);
  extended_box_ = false;
}

void SafetyLayer::set_extended_box() noexcept {
  const auto s = cfg_.settled.as_array();
  for (int i = 0; i < kDofCount; ++i)
    ax_[i].set_box(std::min(cfg_.axis[i].x_lo, s[i]), std::max(cfg_.axis[i].x_hi, s[i]));
  extended_box_ = true;
}

void SafetyLayer::reinit_from(const PlatformPose& p) noexcept {
  set_extended_box();
  const auto a = p.as_array();
  for (int i = 0; i < kDofCount; ++i) ax_[i].reset(a[i]);
  legs_ = kin_.inverse(p);
  legs_prev_ = legs_;
  fk_guess_ = p;
}

void SafetyLayer::enter(SafetyState s) noexcept {
  state_ = s;
  stop_done_ = false;
  parked_ = false;
  ramp_done_ = false;
}

bool SafetyLayer::stopped() const noexcept {
  for (int i = 0; i < kDofCount; ++i) {
    const double vt = i < 3 ? cfg_.stop_speed_m_s : cfg_.stop_rate_rad_s;
    if (std::fabs(ax_[i].v()) > vt || std::fabs(ax_[i].a()) > 100.0 * vt) return false;
  }
  return true;
}

void SafetyLayer::start_ramp(const PlatformPose& goal) noexcept {
  set_extended_box();
  const auto g = goal.as_array();
  double dur = cfg_.ramp_min_s;
  const double f = cfg_.ramp_fraction;
  for (int i = 0; i < kDofCount; ++i) {
    ramp_from_[i] = ax_[i].x();
    ramp_to_[i] = g[i];
    const double D = std::fabs(g[i] - ramp_from_[i]);
    const AxisLimits& L = cfg_.axis[i];
    // Quintic 10τ³-15τ⁴+6τ⁵: peak |v| = 1.875 D/t, |a| = 5.7735 D/t², |j| = 60 D/t³.
    dur = std::max({dur, 1.875 * D / (f * L.v_max), std::sqrt(5.7735 * D / (f * L.a_max)),
                    std::cbrt(60.0 * D / (f * L.j_max))});
  }
  ramp_duration_s_ = dur;
  ramp_cycle_ = 0;
  ramp_done_ = false;
}

void SafetyLayer::latch(Fault f, time_ns now, std::uint32_t detail) noexcept {
  const int i = static_cast<int>(f);
  FaultRecord& r = out_.faults[i];
  if (r.latched) return;
  const bool had_any = out_.latched_faults != 0;
  const Reaction before = had_any ? reaction_of(out_.worst_fault) : Reaction::kStopPark;
  r.latched = true;
  r.time = now;
  r.detail = detail;
  out_.latched_faults |= fault_bit(f);
  if (!had_any || static_cast<int>(f) > static_cast<int>(out_.worst_fault)) out_.worst_fault = f;
  if (state_ == SafetyState::kEstop) return;  // e-stop reaction already the strongest motion
  if (state_ != SafetyState::kFault) {
    enter(SafetyState::kFault);
  } else if (reaction_of(out_.worst_fault) > before) {
    stop_done_ = false;  // escalated: stop again (completes at once if already stopped)
    parked_ = false;
  }
}

bool SafetyLayer::cause_present(Fault f) const noexcept {
  switch (f) {
    case Fault::kStaleInput: return cycles_since_cue_ >= cfg_.stale_cycles;
    case Fault::kOverrun: return overrun_count_ > static_cast<std::uint32_t>(cfg_.overrun_max);
    case Fault::kLegEnvelope: return false;
    case Fault::kFkMismatch: return fk_now_bad_;
    case Fault::kFollowingError: return follow_now_;
    case Fault::kFeedbackLost: return !have_feedback_;
    case Fault::kDriveFault: return drive_fault_mask_ != 0;
    case Fault::kInternal: return false;
    case Fault::kCount: break;
  }
  return false;
}

bool SafetyLayer::command(OperatorCommand c, time_ns now, const char** why) noexcept {
  (void)now;
  const char* reason = nullptr;
  switch (c) {
    case OperatorCommand::kEstop:
      if (state_ != SafetyState::kEstop) enter(SafetyState::kEstop);
      return true;  // never refused
    case OperatorCommand::kEngage:
      if (state_ != SafetyState::kSettled) {
        reason = "engage: only from SETTLED";
      } else if (out_.latched_faults != 0) {
        reason = "engage: faults latched";
      } else {
        enter(SafetyState::kEngaging);
        stop_done_ = true;
        start_ramp(PlatformPose{});
        return true;
      }
      break;
    case OperatorCommand::kPark:
      if (state_ == SafetyState::kEngaging || state_ == SafetyState::kEngaged) {
        enter(SafetyState::kParking);  // controlled stop first, then the ramp
        return true;
      }
      if (state_ == SafetyState::kOff) {
        if (!have_feedback_) {
          reason = "park: no drive feedback, platform position unknown";
        } else if (drive_fault_mask_ != 0 || estop_input_) {
          reason = "park: drive fault or e-stop chain open";
        } else {
          const kinematics::FkResult r = kin_.forward(leg_actual_, fk_guess_);
          if (!r.converged) {
            reason = "park: forward kinematics of the actual legs did not converge";
          } else {
            const auto p = r.pose.as_array();
            const auto s = cfg_.settled.as_array();
            bool inside = true;
            for (int i = 0; i < kDofCount; ++i)
              inside = inside && p[i] >= std::min(cfg_.axis[i].x_lo, s[i]) &&
                       p[i] <= std::max(cfg_.axis[i].x_hi, s[i]);
            if (!inside) {
              reason = "park: platform outside the safety box; move it by hand";
            } else {
              reinit_from(r.pose);
              span_pending_ = true;
              enter(SafetyState::kParking);
              stop_done_ = true;
              start_ramp(cfg_.settled);
              return true;
            }
          }
        }
      } else if (state_ == SafetyState::kSettled) {
        reason = "park: already settled";
      } else if (state_ == SafetyState::kParking) {
        reason = "park: already parking";
      } else {
        reason = "park: reset the fault / e-stop first";
      }
      break;
    case OperatorCommand::kReset:
      if (state_ != SafetyState::kFault && state_ != SafetyState::kEstop) {
        reason = "reset: nothing to reset";
        break;
      }
      if (state_ == SafetyState::kEstop && estop_input_) {
        reason = "reset: e-stop chain still open";
        break;
      }
      for (int i = 0; i < kFaultCount; ++i) {
        if (out_.faults[i].latched && cause_present(static_cast<Fault>(i))) {
          reason = "reset: the cause of a latched fault is still present";
          break;
        }
      }
      if (reason) break;
      {
        const bool disabled = out_.drive == DriveCommand::kDisable;
        const bool parked_ok = state_ == SafetyState::kFault && parked_ && !disabled;
        if (!parked_ok && !disabled) {
          reason = "reset: controlled stop / park not finished";
          break;
        }
        out_.latched_faults = 0;
        out_.worst_fault = Fault::kCount;
        for (auto& f : out_.faults) f = FaultRecord{};
        follow_cycles_ = 0;
        fk_mismatch_ = 0;
        if (parked_ok) {
          enter(SafetyState::kSettled);
        } else {
          enter(SafetyState::kOff);
        }
        return true;
      }
  }
  ++counters_.refused_commands;
  if (why) *why = reason;
  return false;
}

int SafetyLayer::legs_ok(const std::array<double, kDofCount>& alpha, LegLengths& legs,
                         PlatformPose& pose, bool fallback) const noexcept {
  std::array<double, kDofCount> x{}, xs{}, dv{};
  for (int i = 0; i < kDofCount; ++i) {
    x[i] = ax_[i].x() + (ax_[i].v() + alpha[i] * T_) * T_;  // same expression as apply()
    xs[i] = x[i] + ax_[i].stop_offset(alpha[i]);              // where the brake would stop
    // Velocity still gained while the acceleration ramps to zero at full jerk.
    dv[i] = alpha[i] * std::fabs(alpha[i]) / (2.0 * cfg_.axis[i].j_max) + 0.5 * alpha[i] * T_;
  }
  pose = PlatformPose::from_array(x);
  // One IK + the cheap workspace check (stroke, cones, clearance) from the same leg vectors;
  // conditioning is monitored on the emitted pose only (limit_and_emit).
  kinematics::WorkspaceCheck w;
  if (cfg_.check_workspace)
    legs = kin_.inverse_and_check(pose, w, kinematics::CheckLevel::kFast);
  else
    legs = kin_.inverse(pose);
  const double Ls = cfg_.leg_speed_max_m_s;
  // A candidate keeps one jerk step of leg acceleration in reserve for the brake after it.
  const double La = fallback ? cfg_.leg_accel_max_m_s2 : cfg_.leg_accel_max_m_s2 - leg_acc_reserve_;
  bool hard_only = false;
  for (int i = 0; i < kLegCount; ++i) {
    const double l = legs[i];
    if (!std::isfinite(l) || l < cfg_.leg_lo_m || l > cfg_.leg_hi_m) return 0;
    const double u = (l - legs_[i]) / T_;
    const double u_prev = (legs_[i] - legs_prev_[i]) / T_;
    const double acc = (u - u_prev) / T_;
    if (std::fabs(u) > Ls || std::fabs(acc) > cfg_.leg_accel_max_m_s2) return 0;
    if (std::fabs(acc) > La) hard_only = true;
  }
  if (cfg_.check_workspace && (!w.cones_ok || !w.clearance_ok)) return 0;
  if (hard_only) return 1;
  // Look-ahead 1: the legs where the pose-space brake would stop, inside the stroke by a path
  // margin. Near the stroke ends the braking PATH is checked too: IK at 8 points of the axes'
  // braking plans (each axis held once it has stopped); between points the leg length is
  // smooth and the margin covers its curvature.
  // A leg already inside the margin band (it cannot have left the stroke) may stay there or
  // move out, but not go deeper: otherwise a platform resting in the band could never move.
  const double m = kLookaheadMargin_m;
  std::array<double, kLegCount> blo{}, bhi{};
  for (int i = 0; i < kLegCount; ++i) {
    bhi[i] = std::max(cfg_.leg_hi_m - m, std::min(cfg_.leg_hi_m, legs_[i]));
    blo[i] = std::min(cfg_.leg_lo_m + m, std::max(cfg_.leg_lo_m, legs_[i]));
  }
  const LegLengths ls = kin_.inverse(PlatformPose::from_array(xs));
  double near = 1e9;
  for (int i = 0; i < kLegCount; ++i) {
    if (!(ls[i] >= blo[i] && ls[i] <= bhi[i])) return 1;
    near = std::min({near, ls[i] - cfg_.leg_lo_m, cfg_.leg_hi_m - ls[i], legs[i] - cfg_.leg_lo_m,
                     cfg_.leg_hi_m - legs[i]});
  }
  if (near < kPathCheckBand_m) {
    double n_stop = 0;
    for (int i = 0; i < kDofCount; ++i) n_stop = std::max(n_stop, ax_[i].stop_samples(alpha[i]));
    for (int k = 1; k < kPathPoints; ++k) {
      const double idx = std::ceil(n_stop * k / kPathPoints);
      std::array<double, kDofCount> xp{};
      for (int i = 0; i < kDofCount; ++i) xp[i] = x[i] + ax_[i].path_offset(alpha[i], idx);
      const LegLengths lp = kin_.inverse(PlatformPose::from_array(xp));
      for (int i = 0; i < kLegCount; ++i)
        if (!(lp[i] >= blo[i] && lp[i] <= bhi[i])) return 1;
    }
  }
  // Look-ahead 2: leg speed after the pose accelerations have ramped out.
  const LegLengths du = kin_.leg_rates(pose, PlatformPose::from_array(dv));
  for (int i = 0; i < kLegCount; ++i) {
    const double u = (legs[i] - legs_[i]) / T_;
    if (!(std::fabs(u + du[i]) <= (1.0 - kLookaheadSpeedReserve) * Ls)) return 1;
  }
  return 2;
}

void SafetyLayer::limit_and_emit(const std::array<double, kDofCount>& x_star,
                                 const std::array<double, kDofCount>& v_star,
                                 bool velocity_only) noexcept {
  std::uint64_t shaped_before = 0, conflicts_before = 0;
  for (const auto& a : ax_) {
    shaped_before += a.stats().shaped;
    conflicts_before += a.stats().conflicts;
  }
  std::array<double, kDofCount> alpha{};
  for (int i = 0; i < kDofCount; ++i) alpha[i] = ax_[i].choose(x_star[i], v_star[i], velocity_only);
  LegLengths legs{};
  PlatformPose pose{};
  bool scaled = false;
  if (legs_ok(alpha, legs, pose, false) < 2) {
    scaled = true;
    // Fallbacks, both pose-space admissible: the braking plans' samples, and the smooth stop.
    std::array<double, kDofCount> b1{}, b2{};
    for (int i = 0; i < kDofCount; ++i) {
      b1[i] = ax_[i].plan_brake();
      b2[i] = ax_[i].brake();
    }
    LegLengths l1{}, l2{};
    PlatformPose p1{}, p2{};
    const int g1 = legs_ok(b1, l1, p1, true);
    const int g2 = g1 == 2 ? 0 : legs_ok(b2, l2, p2, true);
    if (g1 == 2 || g2 == 2) {
      // Largest s in [0, 1] with G(β + s(α - β)) fully met; every mix is pose-space admissible.
      const auto& beta = g1 == 2 ? b1 : b2;
      double lo = 0.0, hi = 1.0;
      LegLengths l_lo = g1 == 2 ? l1 : l2;
      PlatformPose p_lo = g1 == 2 ? p1 : p2;
      for (int k = 0; k < kScaleSteps; ++k) {
        const double s = 0.5 * (lo + hi);
        std::array<double, kDofCount> mix{};
        for (int i = 0; i < kDofCount; ++i) mix[i] = beta[i] + s * (alpha[i] - beta[i]);
        LegLengths lm{};
        PlatformPose pm{};
        if (legs_ok(mix, lm, pm, false) == 2) {
          lo = s;
          l_lo = lm;
          p_lo = pm;
        } else {
          hi = s;
        }
      }
      for (int i = 0; i < kDofCount; ++i) alpha[i] = beta[i] + lo * (alpha[i] - beta[i]);
      legs = l_lo;
      pose = p_lo;
    } else if (g1 == 1 || g2 == 1) {
      // This sample meets every leg limit; the look-ahead could not be met (counted). The
      // smooth stop is preferred: it comes to rest, the plan samples alone can chatter at v = 0.
      alpha = g2 == 1 ? b2 : b1;
      legs = g2 == 1 ? l2 : l1;
      pose = g2 == 1 ? p2 : p1;
      ++counters_.leg_lookahead_misses;
    } else {
      alpha = b2;
      legs = l2;
      pose = p2;
      if (g1 == 2) legs_ok(b2, legs, pose, true);  // (g2 not evaluated when g1 == 2)
      ++counters_.leg_fallback_failures;
      latch(Fault::kLegEnvelope, out_.now, 0);
    }
  }
  for (int i = 0; i < kDofCount; ++i) ax_[i].apply(alpha[i]);
  std::uint64_t shaped_after = 0, conflicts_after = 0;
  for (const auto& a : ax_) {
    shaped_after += a.stats().shaped;
    conflicts_after += a.stats().conflicts;
  }
  out_.shaped = shaped_after != shaped_before || scaled;
  out_.leg_scaled = scaled;
  counters_.shaped_cycles += out_.shaped ? 1 : 0;
  counters_.leg_scaled_cycles += scaled ? 1 : 0;
  counters_.limiter_conflicts += conflicts_after - conflicts_before;
  legs_prev_ = legs_;
  legs_ = legs;
  out_.pose = pose;
  if (cfg_.check_workspace && counters_.cycles % kConditionEvery == 0) {
    out_.condition_number = kin_.condition_number(pose);
    ++counters_.condition_checks;
    if (!(out_.condition_number <= kin_.config().condition_max)) ++counters_.condition_exceeded;
  }
}

void SafetyLayer::hold_emit() noexcept {
  std::array<double, kDofCount> x{}, v{};
  for (int i = 0; i < kDofCount; ++i) x[i] = ax_[i].x();
  limit_and_emit(x, v, false);
}

void SafetyLayer::watch_feedback(const SafetyInput& in) noexcept {
  const bool enabled = out_.drive != DriveCommand::kDisable;
  // Following error: actual legs vs the command feedback_delay_cycles ago.
  const int delay = cfg_.feedback_delay_cycles;
  if (have_feedback_ && hist_count_ > delay) {
    const LegLengths& cmd = cmd_hist_[static_cast<std::size_t>((hist_count_ - 1 - delay) % kHistory)];
    double err = 0.0;
    std::uint32_t legs_bad = 0;
    for (int i = 0; i < kLegCount; ++i) {
      const double e = std::fabs(in.leg_actual_m[i] - cmd[i]);
      err = std::max(err, e);
      if (e > cfg_.following_error_m) legs_bad |= 1u << i;
    }
    follow_now_ = legs_bad != 0;
    follow_cycles_ = follow_now_ ? follow_cycles_ + 1 : 0;
    if (enabled && follow_cycles_ >= cfg_.following_error_cycles)
      latch(Fault::kFollowingError, in.now, legs_bad);
    // Forward kinematics of the actual legs vs the commanded pose, every N cycles.
    if (counters_.cycles % static_cast<std::uint64_t>(cfg_.fk_every_cycles) == 0) {
      ++counters_.fk_checks;
      const kinematics::FkResult r = kin_.forward(in.leg_actual_m, fk_guess_);
      const PlatformPose& c = pose_hist_[static_cast<std::size_t>((hist_count_ - 1 - delay) % kHistory)];
      bool bad = !r.converged;
      if (!bad) {
        const double dl = std::max({std::fabs(r.pose.x_m - c.x_m), std::fabs(r.pose.y_m - c.y_m),
                                    std::fabs(r.pose.z_m - c.z_m)});
        const double da = std::max({std::fabs(r.pose.roll_rad - c.roll_rad),
                                    std::fabs(r.pose.pitch_rad - c.pitch_rad),
                                    std::fabs(r.pose.yaw_rad - c.yaw_rad)});
        bad = dl > cfg_.fk_tolerance_m || da > cfg_.fk_tolerance_rad;
        fk_guess_ = r.pose;
      } else {
        ++counters_.fk_failures;
        fk_guess_ = c;
      }
      fk_now_bad_ = bad;
      fk_mismatch_ = bad ? fk_mismatch_ + 1 : 0;
      if (enabled && fk_mismatch_ >= cfg_.fk_mismatch_checks)
        latch(Fault::kFkMismatch, in.now, static_cast<std::uint32_t>(fk_mismatch_));
    }
  } else if (!have_feedback_) {
    follow_cycles_ = 0;
  }
}

const SafetyOutput& SafetyLayer::step(const SafetyInput& in) noexcept {
  ++counters_.cycles;
  out_.cycle = counters_.cycles;
  out_.now = in.now;
  const bool span_from_command = span_pending_;  // set by command(park) from OFF
  span_pending_ = false;
  out_.span_start = false;

  // 1. Clock and overruns.
  bool late = false;
  if (have_now_) {
    const time_ns dt = in.now - last_now_;
    if (dt <= 0) latch(Fault::kInternal, in.now, 1);
    late = dt * 100 > cfg_.period_ns * cfg_.late_factor_percent;
  }
  have_now_ = true;
  last_now_ = in.now;
  {
    const std::uint64_t W = static_cast<std::uint64_t>(cfg_.overrun_window_cycles);
    const std::uint64_t idx = counters_.cycles % W;
    std::uint64_t& word = overrun_bits_[idx / 64];
    const std::uint64_t bit = 1ull << (idx % 64);
    if (word & bit) --overrun_count_;
    word &= ~bit;
    if (in.overrun || late) {
      word |= bit;
      ++overrun_count_;
    }
    out_.overruns_in_window = overrun_count_;
    if (state_ != SafetyState::kOff && overrun_count_ > static_cast<std::uint32_t>(cfg_.overrun_max))
      latch(Fault::kOverrun, in.now, overrun_count_);
  }

  // 2. Drives and e-stop chain.
  have_feedback_ = in.have_feedback && finite_legs(in.leg_actual_m);
  if (have_feedback_) leg_actual_ = in.leg_actual_m;
  no_feedback_cycles_ = have_feedback_ ? 0 : no_feedback_cycles_ + 1;
  drive_fault_mask_ = in.drive_fault_mask;
  estop_input_ = in.estop_input;
  const bool drives_on = out_.drive != DriveCommand::kDisable;
  if (drives_on && no_feedback_cycles_ >= cfg_.feedback_lost_cycles)
    latch(Fault::kFeedbackLost, in.now, static_cast<std::uint32_t>(no_feedback_cycles_));
  if (state_ != SafetyState::kOff && drive_fault_mask_ != 0)
    latch(Fault::kDriveFault, in.now, drive_fault_mask_);
  if (estop_input_ && state_ != SafetyState::kEstop) enter(SafetyState::kEstop);

  // 3. Cue: anything non-finite is ignored (counts as no new cue).
  const bool cue_finite = finite6(in.cue);
  const bool new_seq = !have_seq_ || in.cue_seq != last_seq_;
  have_seq_ = true;
  last_seq_ = in.cue_seq;
  if (!cue_finite) ++counters_.invalid_cues;
  if (cue_finite && new_seq) {
    cue_prev_ = cue_;
    cue_prev_valid_ = cue_valid_;
    const auto c = in.cue.as_array();
    for (int i = 0; i < kDofCount; ++i) cue_[i] = std::clamp(c[i], cfg_.axis[i].x_lo, cfg_.axis[i].x_hi);
    cue_valid_ = true;
    cycles_since_cue_ = 0;
  } else if (cycles_since_cue_ < (1 << 30)) {
    ++cycles_since_cue_;
    cue_prev_ = cue_;  // target held: its velocity is zero
  }
  if (state_ == SafetyState::kEngaged && cycles_since_cue_ >= cfg_.stale_cycles)
    latch(Fault::kStaleInput, in.now, static_cast<std::uint32_t>(cycles_since_cue_));

  // 4. State machine and motion.
  DriveCommand drive = DriveCommand::kDisable;
  std::array<double, kDofCount> xs{}, vs{};
  auto ramp_target = [&]() {
    const double tau = std::min(1.0, static_cast<double>(ramp_cycle_) * T_ / ramp_duration_s_);
    const double s = tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau));
    const double ds = 30.0 * tau * tau * (1.0 - tau) * (1.0 - tau) / ramp_duration_s_;
    for (int i = 0; i < kDofCount; ++i) {
      const double D = ramp_to_[i] - ramp_from_[i];
      xs[i] = ramp_from_[i] + D * s;
      vs[i] = D * ds;
    }
    ++ramp_cycle_;
    if (tau >= 1.0) ramp_done_ = true;
    limit_and_emit(xs, vs, false);
  };
  auto stop_motion = [&]() {
    limit_and_emit(xs, vs, true);
    if (stopped()) stop_done_ = true;
  };
  // Hold: in a disabled state the setpoints are frozen (no limiter step).
  auto freeze = [&]() {
    legs_prev_ = legs_;
    out_.shaped = false;
    out_.leg_scaled = false;
  };

  switch (state_) {
    case SafetyState::kOff: {
      freeze();
      drive = DriveCommand::kDisable;
      if (have_feedback_ && drive_fault_mask_ == 0 && !estop_input_ && out_.latched_faults == 0 &&
          !span_from_command) {
        const LegLengths ls = kin_.inverse(cfg_.settled);
        bool at = true;
        for (int i = 0; i < kLegCount; ++i)
          at = at && std::fabs(in.leg_actual_m[i] - ls[i]) <= cfg_.settled_tolerance_m;
        if (at) {
          reinit_from(cfg_.settled);
          enter(SafetyState::kSettled);
          hold_emit();
          drive = DriveCommand::kHold;
        }
      }
      break;
    }
    case SafetyState::kSettled:
      hold_emit();
      drive = DriveCommand::kHold;
      break;
    case SafetyState::kEngaging:
      ramp_target();
      drive = DriveCommand::kEnable;
      if (ramp_done_ && stopped()) {
        bool safe = true;
        for (int i = 0; i < kDofCount; ++i)
          safe = safe && ax_[i].is_safe_in(cfg_.axis[i].x_lo, cfg_.axis[i].x_hi);
        if (safe) {
          set_table1_box();
          enter(SafetyState::kEngaged);
        }
      }
      break;
    case SafetyState::kEngaged: {
      for (int i = 0; i < kDofCount; ++i) {
        xs[i] = cue_valid_ ? cue_[i] : ax_[i].x();
        const double vc = cue_prev_valid_ ? (cue_[i] - cue_prev_[i]) / T_ : 0.0;
        vs[i] = std::clamp(vc, -cfg_.axis[i].v_max, cfg_.axis[i].v_max);
      }
      limit_and_emit(xs, vs, false);
      drive = DriveCommand::kEnable;
      break;
    }
    case SafetyState::kParking:
      drive = DriveCommand::kEnable;
      if (!stop_done_) {
        stop_motion();
        if (stop_done_) start_ramp(cfg_.settled);
      } else {
        ramp_target();
        if (ramp_done_ && stopped()) enter(SafetyState::kSettled);
      }
      break;
    case SafetyState::kFault: {
      const Reaction r = reaction_of(out_.worst_fault);
      const DriveCommand moving = r == Reaction::kQuickStop ? DriveCommand::kQuickStop
                                                            : DriveCommand::kEnable;
      if (out_.drive == DriveCommand::kDisable && r != Reaction::kStopPark) {
        freeze();  // stopped and disabled: stay so until reset
        drive = DriveCommand::kDisable;
      } else if (!stop_done_) {
        stop_motion();
        drive = moving;
        if (stop_done_ && r == Reaction::kStopPark) start_ramp(cfg_.settled);
      } else if (r == Reaction::kStopPark) {
        if (!parked_) {
          ramp_target();
          drive = DriveCommand::kEnable;
          if (ramp_done_ && stopped()) parked_ = true;
        } else {
          hold_emit();
          drive = DriveCommand::kHold;
        }
      } else {
        freeze();
        drive = DriveCommand::kDisable;
      }
      break;
    }
    case SafetyState::kEstop: {
      const bool quick = out_.latched_faults != 0 &&
                         reaction_of(out_.worst_fault) == Reaction::kQuickStop;
      if (out_.drive == DriveCommand::kDisable) {
        freeze();
        drive = DriveCommand::kDisable;
      } else if (!stop_done_) {
        stop_motion();
        drive = quick ? DriveCommand::kQuickStop : DriveCommand::kEnable;
      } else {
        freeze();
        drive = DriveCommand::kDisable;  // category 1: power removed once stopped
      }
      break;
    }
  }

  // Internal consistency: a non-finite state can only come from a bug; freeze and quick-stop.
  bool finite = finite_legs(legs_);
  for (const auto& a : ax_) finite = finite && std::isfinite(a.x()) && std::isfinite(a.v());
  if (!finite) {
    latch(Fault::kInternal, in.now, 2);
    legs_ = out_.legs_m;
    drive = DriveCommand::kQuickStop;
  }

  out_.span_start = span_from_command ||
                    (drive != DriveCommand::kDisable && out_.drive == DriveCommand::kDisable);
  out_.drive = drive;
  out_.state = state_;
  out_.stopping = (state_ == SafetyState::kFault || state_ == SafetyState::kEstop ||
                   state_ == SafetyState::kParking) && !stop_done_;
  out_.legs_m = legs_;
  // History for the feedback watchdogs.
  cmd_hist_[static_cast<std::size_t>(hist_count_ % kHistory)] = legs_;
  pose_hist_[static_cast<std::size_t>(hist_count_ % kHistory)] = out_.pose;
  ++hist_count_;

  // 5. Feedback watchdogs (compare with the command they answer).
  watch_feedback(in);
  return out_;
}

}  // namespace wavecue::safety
