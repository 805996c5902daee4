// Seqlock read/write and SPSC push/pop (docs/realtime.md, "Measured").
#include <benchmark/benchmark.h>

#include <atomic>
#include <memory>
#include <thread>

#include "wavecue/rt/record.hpp"
#include "wavecue/rt/seqlock.hpp"
#include "wavecue/rt/spsc_ring.hpp"

namespace {
using namespace wavecue::rt;

struct P400 { double v[50]; };  // ~ the physics -> motion hand-over (PhysicsOut is 408 B)

void BM_SeqlockWrite(benchmark::State& s) {
  auto q = std::make_unique<Seqlock<P400>>();
  P400 p{};
  for (auto _ : s) {
    p.v[0] += 1;
    q->write(p);
    benchmark::ClobberMemory();
  }
  s.SetBytesProcessed(static_cast<std::int64_t>(s.iterations()) * static_cast<std::int64_t>(sizeof p));
}
BENCHMARK(BM_SeqlockWrite);

void BM_SeqlockReadUncontended(benchmark::State& s) {
  auto q = std::make_unique<Seqlock<P400>>();
  P400 p{};
  q->write(p);
  for (auto _ : s) {
    benchmark::DoNotOptimize(q->read(p));
    benchmark::DoNotOptimize(p);
  }
}
BENCHMARK(BM_SeqlockReadUncontended);

// A reader while another thread writes at ~1 MHz (far more often than the 1 kHz controller).
void BM_SeqlockReadWithWriter(benchmark::State& s) {
  auto q = std::make_unique<Seqlock<P400>>();
  P400 w{};
  q->write(w);
  std::atomic<bool> stop{false};
  std::thread writer([&] {
    P400 x{};
    while (!stop.load(std::memory_order_relaxed)) {
      x.v[0] += 1;
      q->write(x);
      for (int i = 0; i < 200; ++i) benchmark::DoNotOptimize(i);
    }
  });
  P400 p{};
  std::int64_t busy = 0;
  for (auto _ : s) {
    int retries = 0;
    busy += q->read(p, 64, &retries) != ReadStatus::kOk;
    benchmark::DoNotOptimize(p);
  }
  stop.store(true);
  writer.join();
  s.counters["busy"] = static_cast<double>(busy);
}
BENCHMARK(BM_SeqlockReadWithWriter)->UseRealTime();

void BM_SpscPushPopRecord(benchmark::State& s) {
  auto r = std::make_unique<RecordRing>();
  Record rec{};
  for (auto _ : s) {
    r->push(rec);
    r->pop(rec);
    benchmark::DoNotOptimize(rec);
  }
}
BENCHMARK(BM_SpscPushPopRecord);

void BM_SpscTwoThreads(benchmark::State& s) {
  auto r = std::make_unique<SpscRing<std::uint64_t, 1024>>();
  std::atomic<bool> stop{false};
  std::thread consumer([&] {
    std::uint64_t v;
    while (!stop.load(std::memory_order_relaxed)) {
      while (r->pop(v)) benchmark::DoNotOptimize(v);
    }
  });
  std::uint64_t i = 0;
  for (auto _ : s) {
    while (!r->push(i)) {}
    ++i;
  }
  stop.store(true);
  consumer.join();
}
BENCHMARK(BM_SpscTwoThreads)->UseRealTime();
}  // namespace

BENCHMARK_MAIN();
