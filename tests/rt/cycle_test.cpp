#include "wavecue/rt/cycle.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "alloc_counter.hpp"

namespace wavecue::rt {
namespace {

// A fake clock: sleep_until jumps to the deadline plus a scripted wake latency; the cycle
// function advances time by a scripted execution time.
struct FakeClock {
  time_ns t = 1'000'000'000;
  std::vector<time_ns> latency;  // per sleep
  std::size_t k = 0;
  time_ns now() const noexcept { return t; }
  void sleep_until(time_ns d) noexcept {
    const time_ns lat = k < latency.size() ? latency[k] : 0;
    ++k;
    if (d > t) t = d;
    t += lat;
  }
};

constexpr time_ns kP = kNsPerMs;

TEST(Cycle, OnTimeGridHasNoDrift) {
  FakeClock clk;
  clk.latency.assign(1000, 50 * kNsPerUs);
  auto st = std::make_unique<TimingStats>();
  CycleScheduler s(kP, LatePolicy::kSkip, 5);
  std::vector<time_ns> deadlines;
  int n = 0;
  run_periodic(clk, s, *st, [&](const CycleInfo& c) { deadlines.push_back(c.deadline); clk.t += 100 * kNsPerUs; },
               [&] { return ++n > 1000; }, clk.t);
  ASSERT_EQ(deadlines.size(), 1000u);
  for (std::size_t i = 0; i < deadlines.size(); ++i)
    EXPECT_EQ(deadlines[i], 1'000'000'000 + static_cast<time_ns>(i + 1) * kP);
  EXPECT_EQ(st->overruns.load(), 0u);
  EXPECT_EQ(st->wake.count(), 1000u);
  const auto w = st->wake.summary();
  EXPECT_DOUBLE_EQ(w.max_us, 50.0);
  EXPECT_DOUBLE_EQ(w.p99_us, 50.0);
  const auto e = st->exec.summary();
  EXPECT_DOUBLE_EQ(e.max_us, 100.0);
}

TEST(Cycle, SkipPolicyDropsMissedDeadlinesAndKeepsPhase) {
  FakeClock clk;
  auto st = std::make_unique<TimingStats>();
  CycleScheduler s(kP, LatePolicy::kSkip, 5);
  std::vector<CycleInfo> seen;
  int n = 0;
  // Cycle 2 runs 3.5 ms: deadlines of cycles 3,4,5 are missed; the next one run is cycle 6.
  run_periodic(clk, s, *st, [&](const CycleInfo& c) {
    seen.push_back(c);
    clk.t += (seen.size() == 3 ? 3500 : 100) * kNsPerUs;
  }, [&] { return ++n > 6; }, clk.t);
  ASSERT_EQ(seen.size(), 6u);
  EXPECT_EQ(seen[2].index, 2u);
  EXPECT_EQ(seen[3].index, 6u);
  EXPECT_EQ(seen[3].deadline, 1'000'000'000 + 7 * kP);
  EXPECT_EQ((seen[3].deadline - 1'000'000'000) % kP, 0);  // still on the grid
  EXPECT_EQ(st->overruns.load(), 1u);
  EXPECT_EQ(st->skipped.load(), 3u);
  EXPECT_EQ(st->caught_up.load(), 0u);
  for (const auto& c : seen) EXPECT_FALSE(c.catching_up);
}

TEST(Cycle, CatchUpRunsMissedCyclesBackToBack) {
  FakeClock clk;
  auto st = std::make_unique<TimingStats>();
  CycleScheduler s(kP, LatePolicy::kCatchUp, 5);
  std::vector<CycleInfo> seen;
  int n = 0;
  run_periodic(clk, s, *st, [&](const CycleInfo& c) {
    seen.push_back(c);
    clk.t += (seen.size() == 2 ? 2500 : 100) * kNsPerUs;
  }, [&] { return ++n > 8; }, clk.t);
  ASSERT_EQ(seen.size(), 8u);
  // No index lost: physics sim time stays in step with the grid.
  for (std::size_t i = 0; i < seen.size(); ++i) EXPECT_EQ(seen[i].index, i);
  EXPECT_TRUE(seen[2].catching_up);
  EXPECT_TRUE(seen[3].catching_up);
  EXPECT_FALSE(seen[5].catching_up);
  EXPECT_EQ(st->overruns.load(), 1u);
  EXPECT_EQ(st->skipped.load(), 0u);
  EXPECT_GE(st->caught_up.load(), 2u);
  // Wake latency is only measured for cycles that slept.
  EXPECT_EQ(st->wake.count(), 8u - st->caught_up.load());
}

TEST(Cycle, CatchUpBeyondBoundSkips) {
  FakeClock clk;
  auto st = std::make_unique<TimingStats>();
  CycleScheduler s(kP, LatePolicy::kCatchUp, 3);
  std::vector<CycleInfo> seen;
  int n = 0;
  run_periodic(clk, s, *st, [&](const CycleInfo& c) {
    seen.push_back(c);
    clk.t += (seen.size() == 1 ? 20'000 : 100) * kNsPerUs;  // 20 ms stall
  }, [&] { return ++n > 3; }, clk.t);
  EXPECT_EQ(st->skipped.load(), 20u);
  EXPECT_EQ(st->caught_up.load(), 0u);
  EXPECT_EQ(seen[1].index, 21u);
}

TEST(Cycle, LoopDoesNotAllocate) {
  FakeClock clk;
  clk.latency.assign(5000, 30 * kNsPerUs);
  auto st = std::make_unique<TimingStats>();
  CycleScheduler s(kP, LatePolicy::kCatchUp, 5);
  int n = 0;
  test::AllocationCounter c;
  run_periodic(clk, s, *st, [&](const CycleInfo& ci) { clk.t += (ci.index % 97 == 0 ? 1500 : 80) * kNsPerUs; },
               [&] { return ++n > 4000; }, clk.t);
  EXPECT_EQ(c.allocations(), 0u);
  EXPECT_EQ(st->cycles.load(), 4000u);
}

}  // namespace
}  // namespace wavecue::rt
