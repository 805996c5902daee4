// Per-cycle cost of the kinematics (targets: IK within the 2 us washout+IK budget, FK <= 10 us).
// Every benchmark also counts heap allocations over its timed loop and reports them
// (`allocs` counter; must read 0).
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>

#include "alloc_counter.hpp"
#include "wavecue/kinematics/platform_config.hpp"
#include "wavecue/kinematics/stewart.hpp"

namespace {

using namespace wavecue;
using namespace wavecue::kinematics;

const Stewart& platform() {
  static const Stewart st(load_platform_config(default_platform_config_path()));
  return st;
}

// A 1 kHz trajectory of combined motion inside the workspace: every DoF at 28 % of its
// Table 1 limit at once (the box corners at 29 % are all reachable, docs/kinematics.md), with
// incommensurate frequencies; tests/kinematics checks every pose of it is reachable.
PlatformPose pose_at(int k) {
  const double t = (k % 120000) * 1e-3;
  const double s = 0.28;
  return {s * 0.085 * std::sin(2.0 * t), s * 0.085 * std::sin(3.1 * t),
          s * 0.085 * std::sin(1.3 * t), s * deg_to_rad(25) * std::sin(2.3 * t),
          s * deg_to_rad(25) * std::sin(1.7 * t), s * deg_to_rad(30) * std::sin(0.9 * t)};
}

void report_allocs(benchmark::State& state, const test::AllocationCounter& c) {
  state.counters["allocs"] = static_cast<double>(c.allocations());
}

void BM_Inverse(benchmark::State& state) {
  const Stewart& st = platform();
  int k = 0;
  test::AllocationCounter c;
  for (auto _ : state) {
    LegLengths l = st.inverse(pose_at(k++));
    benchmark::DoNotOptimize(l);
  }
  report_allocs(state, c);
}
BENCHMARK(BM_Inverse);

void BM_LegRates(benchmark::State& state) {
  const Stewart& st = platform();
  const PlatformPose qd{0.1, 0.1, 0.1, 0.3, 0.3, 0.3};
  int k = 0;
  test::AllocationCounter c;
  for (auto _ : state) {
    LegLengths l = st.leg_rates(pose_at(k++), qd);
    benchmark::DoNotOptimize(l);
  }
  report_allocs(state, c);
}
BENCHMARK(BM_LegRates);

// FK as the controller uses it: from the previous cycle's pose (1 ms earlier). The targets
// are precomputed so the timed loop holds only forward().
void BM_ForwardFromPrevious(benchmark::State& state) {
  const Stewart& st = platform();
  constexpr int kN = 4096;
  static std::array<LegLengths, kN> legs;
  static std::array<PlatformPose, kN> prev;
  for (int i = 0; i < kN; ++i) {
    legs[i] = st.inverse(pose_at(7 * i + 1));  // spread over the trajectory
    prev[i] = pose_at(7 * i);
  }
  int k = 0;
  long iters = 0, fails = 0;
  test::AllocationCounter c;
  for (auto _ : state) {
    const int i = k++ & (kN - 1);
    FkResult r = st.forward(legs[i], prev[i]);
    benchmark::DoNotOptimize(r);
    iters += r.iterations;
    fails += r.converged ? 0 : 1;
  }
  report_allocs(state, c);
  state.counters["iterations"] = benchmark::Counter(static_cast<double>(iters),
                                                    benchmark::Counter::kAvgIterations);
  state.counters["failures"] = static_cast<double>(fails);
}
BENCHMARK(BM_ForwardFromPrevious);

// FK from home to a corner of the Table 1 box (worst case: most iterations).
void BM_ForwardFromHomeToCorner(benchmark::State& state) {
  const Stewart& st = platform();
  const PlatformPose corner{0.085, 0.085, 0.085, deg_to_rad(25), deg_to_rad(25), deg_to_rad(30)};
  const LegLengths l = st.inverse(corner);
  long iters = 0;
  test::AllocationCounter c;
  for (auto _ : state) {
    FkResult r = st.forward(l, PlatformPose{});
    benchmark::DoNotOptimize(r);
    iters += r.iterations;
  }
  report_allocs(state, c);
  state.counters["iterations"] = benchmark::Counter(static_cast<double>(iters),
                                                    benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_ForwardFromHomeToCorner);

void BM_Check(benchmark::State& state) {
  const Stewart& st = platform();
  int k = 0;
  test::AllocationCounter c;
  for (auto _ : state) {
    WorkspaceCheck w = st.check(pose_at(k++));
    benchmark::DoNotOptimize(w);
  }
  report_allocs(state, c);
}
BENCHMARK(BM_Check);

void BM_ConditionNumber(benchmark::State& state) {
  const Stewart& st = platform();
  int k = 0;
  test::AllocationCounter c;
  for (auto _ : state) {
    double kappa = st.condition_number(pose_at(k++));
    benchmark::DoNotOptimize(kappa);
  }
  report_allocs(state, c);
}
BENCHMARK(BM_ConditionNumber);

// One controller cycle's kinematics: IK + leg rates + check.
void BM_CycleIkRatesCheck(benchmark::State& state) {
  const Stewart& st = platform();
  const PlatformPose qd{0.1, 0.1, 0.1, 0.3, 0.3, 0.3};
  int k = 0;
  test::AllocationCounter c;
  for (auto _ : state) {
    const PlatformPose q = pose_at(k++);
    LegLengths l = st.inverse(q);
    LegLengths r = st.leg_rates(q, qd);
    WorkspaceCheck w = st.check(q);
    benchmark::DoNotOptimize(l);
    benchmark::DoNotOptimize(r);
    benchmark::DoNotOptimize(w);
  }
  report_allocs(state, c);
}
BENCHMARK(BM_CycleIkRatesCheck);

// The cheap per-cycle check (no condition number), and IK + that check from one evaluation.
void BM_CheckFast(benchmark::State& state) {
  const Stewart& st = platform();
  int k = 0;
  test::AllocationCounter c;
  for (auto _ : state) {
    WorkspaceCheck w = st.check(pose_at(k++), CheckLevel::kFast);
    benchmark::DoNotOptimize(w);
  }
  report_allocs(state, c);
}
BENCHMARK(BM_CheckFast);

void BM_CycleIkRatesCheckFast(benchmark::State& state) {
  const Stewart& st = platform();
  const PlatformPose qd{0.1, 0.1, 0.1, 0.3, 0.3, 0.3};
  int k = 0;
  test::AllocationCounter c;
  for (auto _ : state) {
    const PlatformPose q = pose_at(k++);
    WorkspaceCheck w;
    LegLengths l = st.inverse_and_check(q, w, CheckLevel::kFast);
    LegLengths r = st.leg_rates(q, qd);
    benchmark::DoNotOptimize(l);
    benchmark::DoNotOptimize(r);
    benchmark::DoNotOptimize(w);
  }
  report_allocs(state, c);
}
BENCHMARK(BM_CycleIkRatesCheckFast);

}  // namespace

BENCHMARK_MAIN();
