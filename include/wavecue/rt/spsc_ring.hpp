#pragma once
// Lock-free single-producer single-consumer ring of fixed capacity (a power of two).
//
// Used where one side is real-time and must never wait: the motion thread pushes one record
// per cycle for the recorder; the console thread pushes operator commands that the motion
// thread pops at the start of a cycle. push() and pop() are wait-free, noexcept and never
// allocate; a full ring makes push() return false and the producer counts the drop.
//
// Slots are T values (trivially copyable) written by the producer before it publishes the new
// head with release; the consumer reads a slot only after an acquire load of head shows it is
// published, and frees it by a release store of tail. A slot is therefore never accessed by
// both threads at once (no data race). head/tail are 64-bit and never wrap in practice
// (2^64 pushes at 1 MHz is 584,000 years); index = counter & (N-1).

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace wavecue::rt {

template <typename T, std::size_t N>
class SpscRing {
  static_assert(std::is_trivially_copyable_v<T>);
  static_assert(N >= 2 && (N & (N - 1)) == 0, "capacity must be a power of two");

 public:
  static constexpr std::size_t kCapacity = N;

  SpscRing() noexcept = default;
  SpscRing(const SpscRing&) = delete;
  SpscRing& operator=(const SpscRing&) = delete;

  /// Producer only. False (and the value is not stored) when the ring is full.
  bool push(const T& v) noexcept {
    const std::uint64_t h = head_.load(std::memory_order_relaxed);
    if (h - tail_cache_ >= N) {
      tail_cache_ = tail_.load(std::memory_order_acquire);
      if (h - tail_cache_ >= N) {
        dropped_.fetch_add(1, std::memory_order_relaxed);
        return false;
      }
    }
    slots_[h & (N - 1)] = v;
    head_.store(h + 1, std::memory_order_release);
    return true;
  }

  /// Consumer only. False when empty.
  bool pop(T& out) noexcept {
    const std::uint64_t t = tail_.load(std::memory_order_relaxed);
    if (t == head_cache_) {
      head_cache_ = head_.load(std::memory_order_acquire);
      if (t == head_cache_) return false;
    }
    out = slots_[t & (N - 1)];
    tail_.store(t + 1, std::memory_order_release);
    return true;
  }

  /// Approximate fill level (exact when called by either side with the other one idle).
  std::size_t size() const noexcept {
    const std::uint64_t t = tail_.load(std::memory_order_acquire);
    const std::uint64_t h = head_.load(std::memory_order_acquire);
    return static_cast<std::size_t>(h - t);
  }
  /// Pushes refused because the ring was full (producer-side counter, readable anywhere).
  std::uint64_t dropped() const noexcept { return dropped_.load(std::memory_order_relaxed); }
  std::uint64_t pushed() const noexcept { return head_.load(std::memory_order_relaxed); }

 private:
  // Producer-owned and consumer-owned indices on separate cache lines (no false sharing).
  alignas(64) std::atomic<std::uint64_t> head_{0};
  std::uint64_t tail_cache_ = 0;  // producer's last view of tail
  std::atomic<std::uint64_t> dropped_{0};
  alignas(64) std::atomic<std::uint64_t> tail_{0};
  std::uint64_t head_cache_ = 0;  // consumer's last view of head
  alignas(64) std::array<T, N> slots_{};
};

}  // namespace wavecue::rt
