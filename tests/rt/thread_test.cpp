#include "wavecue/rt/thread.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "alloc_counter.hpp"

namespace wavecue::rt {
namespace {

// Real thread on the real clock: asserts only what holds on a loaded VM (cycles happen, at
// most one per deadline, counters consistent), never a latency figure.
TEST(PeriodicThread, RunsOnTheGridAndCountsEverything) {
  auto t = std::make_unique<PeriodicThread>();
  ThreadConfig cfg;
  cfg.name = "test-rt";
  cfg.cpu = 0;
  cfg.priority = 10;  // refused without CAP_SYS_NICE: then it says so once and carries on
  cfg.period = kNsPerMs;
  std::atomic<std::uint64_t> calls{0};
  std::atomic<std::uint64_t> last_index{0};
  std::atomic<bool> monotonic{true};
  const time_ns t0 = monotonic_now();
  t->start(cfg, [&](const CycleInfo& c) {
    if (calls.load() > 0 && c.index <= last_index.load()) monotonic.store(false);
    last_index.store(c.index);
    calls.fetch_add(1);
  }, t0);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  // Nothing allocates while the loop runs (this thread only sleeps).
  test::AllocationCounter c;
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const auto allocs = c.allocations();
  t->stop();
  const time_ns elapsed = monotonic_now() - t0;
  EXPECT_EQ(allocs, 0u);
  EXPECT_TRUE(monotonic.load());
  const auto& st = t->stats();
  EXPECT_EQ(st.cycles.load(), calls.load());
  EXPECT_GT(calls.load(), 50u);
  // Never more cycles than deadlines elapsed (+1 for the one in progress).
  EXPECT_LE(calls.load(), static_cast<std::uint64_t>(elapsed / kNsPerMs) + 1);
  EXPECT_EQ(st.wake.count() + st.caught_up.load(), st.cycles.load());
  EXPECT_TRUE(t->status().pinned.load());
  EXPECT_EQ(t->status().cpu_seen.load(), 0);
}

}  // namespace
}  // namespace wavecue::rt
