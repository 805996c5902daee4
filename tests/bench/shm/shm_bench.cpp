// shm publish (seqlock write of one frame into the POSIX segment) and read (docs/realtime.md).
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <string>

#include "wavecue/shm/shm.hpp"

namespace {
using namespace wavecue;

std::string name() { return "/wavecue-bench-" + std::to_string(getpid()); }

// The common case: the wave components did not change (sea_generation the same).
void BM_ShmPublish(benchmark::State& s) {
  shm::Publisher pub(name(), 1);
  shm::Frame f{};
  f.sea_generation = 1;
  f.wave_count = 64;
  time_ns t = 0;
  for (auto _ : s) {
    f.sim_time_ns = ++t;
    pub.publish(f, t);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_ShmPublish);

// Worst case: every publish rewrites the 64 wave components too (sea changed every frame).
void BM_ShmPublishWithWaves(benchmark::State& s) {
  shm::Publisher pub(name(), 1);
  shm::Frame f{};
  f.wave_count = 64;
  time_ns t = 0;
  for (auto _ : s) {
    f.sea_generation = static_cast<std::uint64_t>(++t);
    pub.publish(f, t);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_ShmPublishWithWaves);

void BM_ShmRead(benchmark::State& s) {
  shm::Publisher pub(name(), 1);
  shm::Frame f{};
  pub.publish(f, 1);
  std::string err;
  auto r = shm::Reader::open(name(), &err);
  for (auto _ : s) {
    benchmark::DoNotOptimize(r->read(f));
    benchmark::DoNotOptimize(f);
  }
  s.SetLabel(std::to_string(sizeof(shm::Frame)) + " B frame");
}
BENCHMARK(BM_ShmRead);
}  // namespace

BENCHMARK_MAIN();
