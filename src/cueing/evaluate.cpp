#include "wavecue/cueing/evaluate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "wavecue/cueing/vestibular.hpp"
#include "wavecue/cueing/washout.hpp"

namespace wavecue::cueing {

namespace {

struct AxisAcc {
  double thr = 0, T = 0;
  double n = 0, se = 0, sb = 0, sp = 0, sbb = 0, spp = 0, sbp = 0;
  bool in_false = false;
  AxisMetrics m;
  void add(double b, double p) {
    n += 1;
    se += (p - b) * (p - b);
    sb += b;
    sp += p;
    sbb += b * b;
    spp += p * p;
    sbp += b * p;
    const bool f = std::fabs(p) > thr && p * b < 0.0;
    if (f) {
      m.false_cue_s += T;
      if (!in_false) ++m.false_cues;
    }
    in_false = f;
  }
  AxisMetrics finish() {
    if (n == 0) return m;
    m.rms_error = std::sqrt(se / n);
    m.boat_rms = std::sqrt(sbb / n);
    m.platform_rms = std::sqrt(spp / n);
    const double vb = sbb / n - (sb / n) * (sb / n), vp = spp / n - (sp / n) * (sp / n);
    const double cov = sbp / n - (sb / n) * (sp / n);
    // Degenerate (a constant signal): no correlation defined.
    m.correlation = (vb > 1e-12 && vp > 1e-12) ? cov / std::sqrt(vb * vp)
                                               : std::numeric_limits<double>::quiet_NaN();
    return m;
  }
};

}  // namespace

ManoeuvreEvaluation evaluate(const CueingConfig& cfg, const std::string& name,
                             std::span<const MotionCue> cues, std::vector<TraceRow>* trace) {
  const double T = cfg.washout.sample_period_s;
  ClassicalWashout wo(cfg);
  VestibularModel boat(cfg.vestibular, T), pf(cfg.vestibular, T);
  std::array<AxisAcc, 3> af{}, aw{};
  for (std::size_t i = 0; i < 3; ++i) {
    af[i].thr = cfg.evaluation.specific_force_threshold_m_s2[i];
    aw[i].thr = cfg.evaluation.angular_rate_threshold_rad_s[i];
    af[i].T = aw[i].T = T;
  }
  ManoeuvreEvaluation ev;
  ev.name = name;
  if (trace) trace->reserve(trace->size() + cues.size());
  for (const auto& c : cues) {
    const PlatformPose pose = wo.step(c);
    const auto& in = wo.internals();
    const Perception pb = boat.step(c.f_H_H, c.w_WH_H);
    const Perception pp = pf.step(in.f_P_P, in.w_FP_P);
    for (std::size_t i = 0; i < 3; ++i) {
      af[i].add(pb.f_m_s2[i], pp.f_m_s2[i]);
      aw[i].add(pb.w_rad_s[i], pp.w_rad_s[i]);
    }
    const auto pa = pose.as_array();
    for (std::size_t i = 0; i < 6; ++i) ev.peak_abs[i] = std::max(ev.peak_abs[i], std::fabs(pa[i]));
    if (wo.status() & kPoseBeyondLimits) ++ev.steps_beyond_limits;
    for (double r : in.tilt_rate_rad_s)
      ev.max_tilt_rate_rad_s = std::max(ev.max_tilt_rate_rad_s, std::fabs(r));
    ++ev.steps;
    if (trace)
      trace->push_back(TraceRow{to_seconds(c.t), c.f_H_H, c.w_WH_H, in.f_P_P, in.w_FP_P,
                                pb.f_m_s2, pb.w_rad_s, pp.f_m_s2, pp.w_rad_s, pa, in.tilt_rad});
  }
  for (std::size_t i = 0; i < 3; ++i) {
    ev.specific_force[i] = af[i].finish();
    ev.angular_rate[i] = aw[i].finish();
  }
  return ev;
}

}  // namespace wavecue::cueing
