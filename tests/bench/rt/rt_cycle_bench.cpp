// The controller's per-cycle functions through the whole chain on a fake clock (the same
// fixture as tests/rt/controller_test.cpp): one physics cycle (boat model step, 549+ cubes)
// and one motion cycle (washout, safety with IK, CANopen master, six in-process legs).
// The legs' own cost is included in the motion figure (in the controller they run elsewhere).
#include <benchmark/benchmark.h>

#include "chain_fixture.hpp"

namespace {
using wavecue::rt::test::Chain;

Chain& engaged_chain() {
  static auto* c = [] {
    auto* ch = new Chain();
    for (int i = 0; i < 20000 && ch->safety->state() != wavecue::safety::SafetyState::kEngaged; ++i) ch->cycle();
    return ch;
  }();
  return *c;
}

void BM_PhysicsPlusMotionCycle(benchmark::State& s) {
  Chain& c = engaged_chain();
  for (auto _ : s) c.cycle();
  s.counters["engaged"] = c.safety->state() == wavecue::safety::SafetyState::kEngaged;
}
BENCHMARK(BM_PhysicsPlusMotionCycle)->Unit(benchmark::kMicrosecond);

void BM_PhysicsCycleOnly(benchmark::State& s) {
  Chain& c = engaged_chain();
  std::uint64_t k = 1'000'000;
  for (auto _ : s) {
    wavecue::rt::CycleInfo ci{k, 0, 0, wavecue::kNsPerMs, false, 0, false};
    c.physics_loop->cycle(ci, 0);
    ++k;
  }
}
BENCHMARK(BM_PhysicsCycleOnly)->Unit(benchmark::kMicrosecond);
}  // namespace

BENCHMARK_MAIN();
