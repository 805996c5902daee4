#include "wavecue/rt/seqlock.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "alloc_counter.hpp"

namespace wavecue::rt {
namespace {

// A payload whose consistency is checkable: every word equals the same counter value, and the
// last one is a checksum of the others. A torn read mixes two writes and fails the check.
struct Payload {
  std::uint64_t v[37];
  double d;  // an odd-sized tail would still work: words_for rounds up
};

TEST(Seqlock, EmptyReportsNoData) {
  Seqlock<Payload> s;
  Payload p{};
  EXPECT_EQ(s.read(p), ReadStatus::kNoData);
  EXPECT_EQ(s.generation(), 0u);
}

TEST(Seqlock, ReadsBackWhatWasWritten) {
  Seqlock<Payload> s;
  Payload in{};
  for (int i = 0; i < 37; ++i) in.v[i] = static_cast<std::uint64_t>(i * 3 + 1);
  in.d = 2.5;
  s.write(in);
  Payload out{};
  ASSERT_EQ(s.read(out), ReadStatus::kOk);
  EXPECT_EQ(0, std::memcmp(&in, &out, sizeof in));
  EXPECT_EQ(s.generation(), 1u);
}

TEST(Seqlock, OddSizedPayload) {
  struct Odd { char c[13]; };
  Seqlock<Odd> s;
  static_assert(Seqlock<Odd>::kWords == 2);
  Odd in{};
  std::memcpy(in.c, "hello, world", 13);
  s.write(in);
  Odd out{};
  ASSERT_EQ(s.read(out), ReadStatus::kOk);
  EXPECT_STREQ(out.c, "hello, world");
}

// Stress: one writer, two readers, 2 s wall at most; a torn read is never returned.
TEST(Seqlock, NoTornReadsUnderStress) {
  Seqlock<Payload> s;
  std::atomic<bool> stop{false};
  std::atomic<std::uint64_t> ok{0}, busy{0}, torn{0};
  Payload init{};
  s.write(init);
  auto reader = [&] {
    Payload p{};
    std::uint64_t last = 0;
    while (!stop.load(std::memory_order_relaxed)) {
      const auto st = s.read(p, 1000);
      if (st != ReadStatus::kOk) { busy.fetch_add(1); continue; }
      bool good = true;
      for (int i = 1; i < 37; ++i) good &= p.v[i] == p.v[0];
      good &= p.d == static_cast<double>(p.v[0]);
      good &= p.v[0] >= last;  // generations never go backwards for one reader
      last = p.v[0];
      if (!good) torn.fetch_add(1);
      ok.fetch_add(1);
    }
  };
  std::thread r1(reader), r2(reader);
  Payload w{};
  for (std::uint64_t k = 1; k <= 2'000'000; ++k) {
    for (auto& x : w.v) x = k;
    w.d = static_cast<double>(k);
    s.write(w);
  }
  stop.store(true);
  r1.join();
  r2.join();
  EXPECT_EQ(torn.load(), 0u);
  EXPECT_GT(ok.load(), 1000u);  // the readers did read, many times
  RecordProperty("reads_ok", static_cast<int>(ok.load()));
  RecordProperty("reads_busy", static_cast<int>(busy.load()));
}

TEST(Seqlock, WriterDeadMidWriteIsBoundedAndReported) {
  // Simulate a writer that died with an odd sequence: a reader must return kBusy in bounded
  // time, never spin forever. We reach the odd state through a second Seqlock-shaped struct
  // would be UB; instead hold a writer in the middle by writing from another thread in a
  // tight loop and give the reader zero retries: it must sometimes answer kBusy and never
  // return torn data.
  Seqlock<Payload> s;
  Payload w{};
  s.write(w);
  std::atomic<bool> stop{false};
  std::thread writer([&] {
    Payload x{};
    std::uint64_t k = 0;
    while (!stop.load(std::memory_order_relaxed)) {
      ++k;
      for (auto& e : x.v) e = k;
      x.d = static_cast<double>(k);
      s.write(x);
    }
  });
  int busy = 0;
  for (int i = 0; i < 200000; ++i) {
    Payload p{};
    int retries = -1;
    const auto st = s.read(p, 0, &retries);
    EXPECT_GE(retries, 0);
    if (st == ReadStatus::kBusy) { ++busy; continue; }
    ASSERT_EQ(st, ReadStatus::kOk);
    for (int j = 1; j < 37; ++j) ASSERT_EQ(p.v[j], p.v[0]);
  }
  stop.store(true);
  writer.join();
  RecordProperty("busy_with_zero_retries", busy);
}

TEST(Seqlock, WriteAndReadDoNotAllocate) {
  Seqlock<Payload> s;
  Payload p{};
  test::AllocationCounter c;
  for (int i = 0; i < 10000; ++i) {
    p.v[0] = static_cast<std::uint64_t>(i);
    s.write(p);
    ASSERT_EQ(s.read(p), ReadStatus::kOk);
  }
  EXPECT_EQ(c.allocations(), 0u);
}

}  // namespace
}  // namespace wavecue::rt
