#pragma once
// Timing statistics of one periodic thread, as cyclictest shows them: a histogram of wake
// latency (actual wake time − programmed deadline) in 1 µs bins, the execution time of the
// cycle function, overruns and skipped / caught-up cycles.
//
// One writer (the periodic thread) updates with relaxed atomics (a load and a store, no
// read-modify-write, so it costs what a plain increment costs); any other thread (console,
// --bench report) may take a snapshot at any time without disturbing the writer. A snapshot
// taken live may mix two consecutive cycles; the figures are statistics, not a hand-over.

#include <algorithm>
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "wavecue/core/conventions.hpp"

namespace wavecue::rt {

/// Histogram in 1 µs bins from 0 to kBins-1 µs, one overflow bin, exact max and sum.
class LatencyHistogram {
 public:
  static constexpr std::size_t kBins = 10'000;  // 0..9,999 µs; above -> overflow

  /// Single writer. Negative samples (woke before the deadline: impossible with ABSTIME, but
  /// a fake clock may do it) count in bin 0.
  void add(time_ns sample) noexcept {
    const time_ns us = sample <= 0 ? 0 : sample / kNsPerUs;
    auto& bin = us >= static_cast<time_ns>(kBins) ? overflow_ : bins_[static_cast<std::size_t>(us)];
    bump(bin);
    bump(count_);
    sum_ns_.store(sum_ns_.load(std::memory_order_relaxed) + (sample > 0 ? sample : 0),
                  std::memory_order_relaxed);
    if (sample > max_ns_.load(std::memory_order_relaxed)) max_ns_.store(sample, std::memory_order_relaxed);
    if (sample < min_ns_.load(std::memory_order_relaxed)) min_ns_.store(sample, std::memory_order_relaxed);
  }

  struct Summary {
    std::uint64_t count = 0;
    double min_us = 0, avg_us = 0, p50_us = 0, p90_us = 0, p99_us = 0, p999_us = 0, max_us = 0;
    std::uint64_t overflow = 0;  // samples >= kBins µs
  };

  /// Percentiles are bin upper edges (a sample in bin k is < k+1 µs), capped at the max:
  /// conservative, never below the true value.
  Summary summary() const noexcept {
    Summary s;
    s.count = count_.load(std::memory_order_relaxed);
    if (s.count == 0) return s;
    s.min_us = static_cast<double>(min_ns_.load(std::memory_order_relaxed)) / 1e3;
    s.max_us = static_cast<double>(max_ns_.load(std::memory_order_relaxed)) / 1e3;
    s.avg_us = static_cast<double>(sum_ns_.load(std::memory_order_relaxed)) / 1e3 /
               static_cast<double>(s.count);
    s.overflow = overflow_.load(std::memory_order_relaxed);
    const double qs[4] = {0.50, 0.90, 0.99, 0.999};
    double* outs[4] = {&s.p50_us, &s.p90_us, &s.p99_us, &s.p999_us};
    std::uint64_t total = 0;
    for (std::size_t i = 0; i < kBins; ++i) total += bins_[i].load(std::memory_order_relaxed);
    total += s.overflow;
    for (int q = 0; q < 4; ++q) {
      const auto rank = static_cast<std::uint64_t>(qs[q] * static_cast<double>(total - 1)) + 1;
      std::uint64_t acc = 0;
      double v = s.max_us;  // in the overflow bin: report the max
      for (std::size_t i = 0; i < kBins; ++i) {
        acc += bins_[i].load(std::memory_order_relaxed);
        if (acc >= rank) { v = static_cast<double>(i + 1); break; }
      }
      *outs[q] = std::min(v, std::max(s.max_us, 0.0));  // no percentile above the max
    }
    return s;
  }

  /// Bin counts (for plots / cyclictest-style dumps). Allocates: not for RT use.
  std::vector<std::uint64_t> bins() const {
    std::vector<std::uint64_t> b(kBins + 1);
    for (std::size_t i = 0; i < kBins; ++i) b[i] = bins_[i].load(std::memory_order_relaxed);
    b[kBins] = overflow_.load(std::memory_order_relaxed);
    return b;
  }
  std::uint64_t count() const noexcept { return count_.load(std::memory_order_relaxed); }

 private:
  static void bump(std::atomic<std::uint64_t>& a) noexcept {
    a.store(a.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
  }
  std::array<std::atomic<std::uint64_t>, kBins> bins_{};
  std::atomic<std::uint64_t> overflow_{0};
  std::atomic<std::uint64_t> count_{0};
  std::atomic<std::int64_t> sum_ns_{0};
  std::atomic<std::int64_t> max_ns_{INT64_MIN};
  std::atomic<std::int64_t> min_ns_{INT64_MAX};
};

/// Everything a periodic thread counts.
struct TimingStats {
  LatencyHistogram wake;   // actual wake − deadline
  LatencyHistogram exec;   // cycle function run time
  std::atomic<std::uint64_t> cycles{0};      // cycle functions run
  std::atomic<std::uint64_t> overruns{0};    // cycles that ended after the next deadline
  std::atomic<std::uint64_t> skipped{0};     // deadlines dropped by the skip policy
  std::atomic<std::uint64_t> caught_up{0};   // cycles run back-to-back to catch up

  static void bump(std::atomic<std::uint64_t>& a, std::uint64_t n = 1) noexcept {
    a.store(a.load(std::memory_order_relaxed) + n, std::memory_order_relaxed);
  }
};

}  // namespace wavecue::rt
