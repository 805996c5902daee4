#include "wavecue/rt/spsc_ring.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <thread>

#include "alloc_counter.hpp"

namespace wavecue::rt {
namespace {

struct Rec {
  std::uint64_t seq;
  std::uint64_t check;  // ~seq
  double pad[6];
};

TEST(SpscRing, FifoOrderAndFull) {
  SpscRing<int, 4> r;
  int v = 0;
  EXPECT_FALSE(r.pop(v));
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(r.push(i));
  EXPECT_FALSE(r.push(99));  // full: refused, counted, nothing overwritten
  EXPECT_EQ(r.dropped(), 1u);
  EXPECT_EQ(r.size(), 4u);
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(r.pop(v));
    EXPECT_EQ(v, i);
  }
  EXPECT_FALSE(r.pop(v));
  EXPECT_TRUE(r.push(5));  // wraps
  ASSERT_TRUE(r.pop(v));
  EXPECT_EQ(v, 5);
}

TEST(SpscRing, TwoThreadsEveryRecordOnceInOrder) {
  auto r = std::make_unique<SpscRing<Rec, 1024>>();
  constexpr std::uint64_t kN = 2'000'000;
  std::thread prod([&] {
    for (std::uint64_t i = 0; i < kN;) {
      Rec x{i, ~i, {}};
      if (r->push(x)) ++i;
    }
  });
  std::uint64_t expect = 0;
  bool bad = false;
  while (expect < kN) {
    Rec x{};
    if (!r->pop(x)) continue;
    if (x.seq != expect || x.check != ~expect) bad = true;
    ++expect;
  }
  prod.join();
  EXPECT_FALSE(bad);
  EXPECT_EQ(expect, kN);
  // The producer retried on full: those refusals are counted as drops by design.
  EXPECT_EQ(r->pushed(), kN);
}

TEST(SpscRing, NoAllocation) {
  auto r = std::make_unique<SpscRing<Rec, 64>>();
  test::AllocationCounter c;
  Rec x{};
  for (int i = 0; i < 10000; ++i) {
    ASSERT_TRUE(r->push(x));
    ASSERT_TRUE(r->pop(x));
  }
  EXPECT_EQ(c.allocations(), 0u);
}

}  // namespace
}  // namespace wavecue::rt
