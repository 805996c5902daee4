#include "wavecue/rt/timing.hpp"

#include <gtest/gtest.h>

#include <memory>

namespace wavecue::rt {
namespace {

TEST(Histogram, PercentilesAreBinUpperEdgesCappedAtMax) {
  auto h = std::make_unique<LatencyHistogram>();
  for (int i = 0; i < 990; ++i) h->add(10 * kNsPerUs + 300);  // 10.3 µs -> bin 10
  for (int i = 0; i < 9; ++i) h->add(200 * kNsPerUs);
  h->add(5 * kNsPerMs);
  const auto s = h->summary();
  EXPECT_EQ(s.count, 1000u);
  EXPECT_DOUBLE_EQ(s.p50_us, 11.0);  // bin 10's upper edge
  EXPECT_DOUBLE_EQ(s.p99_us, 11.0);
  EXPECT_DOUBLE_EQ(s.max_us, 5000.0);
  EXPECT_DOUBLE_EQ(s.min_us, 10.3);
  EXPECT_DOUBLE_EQ(s.p999_us, 201.0);
}

TEST(Histogram, OverflowReportsMax) {
  auto h = std::make_unique<LatencyHistogram>();
  h->add(50 * kNsPerMs);
  const auto s = h->summary();
  EXPECT_EQ(s.overflow, 1u);
  EXPECT_DOUBLE_EQ(s.p99_us, 50'000.0);
}

}  // namespace
}  // namespace wavecue::rt
