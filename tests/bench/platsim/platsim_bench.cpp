// Cost of one 1 ms step of the Simbody platform model (PlatformModel::step_to) on a brisk
// six-axis motion, per integrator, and of the pieces around it. Counters: integrator steps per
// model step, heap allocations per model step (Simbody allocates: this is not real-time code).
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "alloc_counter.hpp"
#include "wavecue/kinematics/stewart.hpp"
#include "wavecue/platsim/platform_model.hpp"

namespace {

using namespace wavecue;

std::vector<LegLengths> trajectory(const kinematics::Stewart& kin, int n) {
  std::vector<LegLengths> legs;
  for (int k = 0; k < n; ++k) {
    const double t = k * 1e-3;
    const PlatformPose q{0.06 * std::sin(3.1 * t), 0.05 * std::sin(2.3 * t + 1), 0.06 * std::sin(4.1 * t),
                         0.2 * std::sin(2.7 * t), 0.2 * std::sin(3.3 * t + 0.5), 0.15 * std::sin(1.9 * t)};
    legs.push_back(kin.inverse(q));
  }
  return legs;
}

void run(benchmark::State& st, platsim::IntegratorKind kind, double accuracy) {
  const auto pf = kinematics::load_platform_config(kinematics::default_platform_config_path());
  auto dyn = platsim::load_dynamics_config(platsim::default_dynamics_config_path());
  dyn.integrator = kind;
  dyn.accuracy = accuracy;
  const kinematics::Stewart kin(pf);
  const auto legs = trajectory(kin, 20000);
  platsim::PlatformModel model(pf, dyn);
  model.reset(platsim::leg_motion_at(legs, 0, 1e-3));
  std::size_t k = 1;
  double loop_err = 0;
  wavecue::test::AllocationCounter c;
  const long steps0 = model.integrator_steps();
  std::int64_t n = 0;
  for (auto _ : st) {
    if (k + 1 >= legs.size()) {  // wrap: start again (outside the timing would skew little)
      st.PauseTiming();
      k = 1;
      model.reset(platsim::leg_motion_at(legs, 0, 1e-3));
      st.ResumeTiming();
    }
    const auto& s = model.step_to(static_cast<double>(k) * 1e-3, platsim::leg_motion_at(legs, k, 1e-3));
    benchmark::DoNotOptimize(s.force_N);
    loop_err = std::max(loop_err, s.loop_error_m);
    ++k;
    ++n;
  }
  st.counters["allocs_per_step"] = static_cast<double>(c.allocations()) / static_cast<double>(std::max<std::int64_t>(1, n));
  st.counters["integrator_steps"] =
      static_cast<double>(model.integrator_steps() - steps0) / static_cast<double>(std::max<std::int64_t>(1, n));
  st.counters["max_loop_err_m"] = loop_err;
  st.counters["failures"] = static_cast<double>(model.failures());
}

void BM_StepRKMerson(benchmark::State& st) { run(st, platsim::IntegratorKind::kRungeKuttaMerson, 1e-6); }
void BM_StepRKMerson_1e3(benchmark::State& st) { run(st, platsim::IntegratorKind::kRungeKuttaMerson, 1e-3); }
void BM_StepRK3(benchmark::State& st) { run(st, platsim::IntegratorKind::kRungeKutta3, 1e-6); }
void BM_StepSemiExplicitEuler2(benchmark::State& st) { run(st, platsim::IntegratorKind::kSemiExplicitEuler2, 1e-6); }
BENCHMARK(BM_StepRKMerson)->Unit(benchmark::kMicrosecond)->MinTime(2.0);
BENCHMARK(BM_StepRKMerson_1e3)->Unit(benchmark::kMicrosecond)->MinTime(2.0);
BENCHMARK(BM_StepRK3)->Unit(benchmark::kMicrosecond)->MinTime(2.0);
BENCHMARK(BM_StepSemiExplicitEuler2)->Unit(benchmark::kMicrosecond)->MinTime(2.0);

// FK of the same legs (what the model's pose is compared with): the cost of the check alone.
void BM_ForwardKinematicsOnly(benchmark::State& st) {
  const auto pf = kinematics::load_platform_config(kinematics::default_platform_config_path());
  const kinematics::Stewart kin(pf);
  const auto legs = trajectory(kin, 20000);
  PlatformPose prev{};
  std::size_t k = 0;
  for (auto _ : st) {
    const auto r = kin.forward(legs[k], prev);
    prev = r.pose;
    benchmark::DoNotOptimize(prev);
    k = (k + 1) % legs.size();
  }
}
BENCHMARK(BM_ForwardKinematicsOnly)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
