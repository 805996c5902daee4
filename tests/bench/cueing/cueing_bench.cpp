// One ClassicalWashout::step() on realistic, changing input (the synthetic manoeuvres cycled),
// plus the vestibular model step for reference. Run from the source tree (reads
// config/cueing/default.yaml):  build/tests/bench/cueing/cueing_bench
#include <benchmark/benchmark.h>

#include <vector>

#include "alloc_counter.hpp"
#include "wavecue/cueing/config.hpp"
#include "wavecue/cueing/manoeuvres.hpp"
#include "wavecue/cueing/vestibular.hpp"
#include "wavecue/cueing/washout.hpp"

using namespace wavecue;
using namespace wavecue::cueing;

namespace {

std::vector<MotionCue> inputs() {
  std::vector<MotionCue> all;
  for (const char* n : {"acceleration", "turn", "waves"}) {
    const auto m = make_manoeuvre(n);
    all.insert(all.end(), m.cues.begin(), m.cues.end());
  }
  return all;
}

void BM_WashoutStep(benchmark::State& state) {
  const auto cfg = load_cueing_file("config/cueing/default.yaml");
  const auto in = inputs();
  ClassicalWashout wo(cfg);
  std::size_t i = 0;
  wavecue::test::AllocationCounter allocs;
  for (auto _ : state) {
    benchmark::DoNotOptimize(wo.step(in[i]));
    if (++i == in.size()) i = 0;
  }
  state.counters["allocs_per_step"] = benchmark::Counter(
      static_cast<double>(allocs.allocations()), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_WashoutStep);

void BM_WashoutStepAtRest(benchmark::State& state) {
  const auto cfg = load_cueing_file("config/cueing/default.yaml");
  ClassicalWashout wo(cfg);
  const MotionCue rest{};
  for (auto _ : state) benchmark::DoNotOptimize(wo.step(rest));
}
BENCHMARK(BM_WashoutStepAtRest);

void BM_VestibularStep(benchmark::State& state) {
  VestibularModel v(VestibularConfig{}, 0.001);
  const auto in = inputs();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(v.step(in[i].f_H_H, in[i].w_WH_H));
    if (++i == in.size()) i = 0;
  }
}
BENCHMARK(BM_VestibularStep);

}  // namespace

BENCHMARK_MAIN();
