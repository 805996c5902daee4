#pragma once
// Single-writer sequence lock written entirely within the C++ memory model.
//
// The payload T (trivially copyable) is stored as an array of std::atomic<uint64_t> words;
// the writer and the readers copy it word by word with relaxed atomic operations, so there is
// no data race and no undefined behaviour even while a reader overlaps a write (the classical
// "memcpy under a seqlock" is a data race in C++). Ordering follows Boehm, "Can seqlocks get
// along with programming language memory models?" (MSPC 2012):
//
//   writer                                   reader
//   s = seq (own copy)                       s1 = seq.load(acquire); odd -> retry
//   seq.store(s+1, relaxed)                  words[i].load(relaxed) ...
//   atomic_thread_fence(release)             atomic_thread_fence(acquire)
//   words[i].store(relaxed) ...              s2 = seq.load(relaxed)
//   seq.store(s+2, release)                  s1 == s2 -> the copy is one whole write
//
// The writer never waits (wait-free, a few ns per word). Readers retry a bounded number of
// times and report failure (a reader never spins forever, even on a writer that died with an
// odd sequence). With one writer the sequence is only written by the writer; readers only
// load, so they cannot disturb it — the same property the shared-memory segment relies on.

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace wavecue::rt {

/// Result of a bounded read.
enum class ReadStatus : std::uint8_t {
  kOk = 0,       // a consistent copy was returned
  kBusy = 1,     // the writer was always mid-write (or died mid-write) within the retry bound
  kNoData = 2,   // nothing was ever written
};

namespace detail {
template <typename T>
inline constexpr std::size_t words_for = (sizeof(T) + 7) / 8;

/// Copies a trivially copyable value into relaxed atomic words (writer side).
template <typename T, std::size_t N>
inline void store_words(std::array<std::atomic<std::uint64_t>, N>& w, const T& v) noexcept {
  std::array<std::uint64_t, N> tmp{};
  std::memcpy(tmp.data(), &v, sizeof(T));
  for (std::size_t i = 0; i < N; ++i) w[i].store(tmp[i], std::memory_order_relaxed);
}
}  // namespace detail

template <typename T>
class Seqlock {
  static_assert(std::is_trivially_copyable_v<T>, "seqlock payload must be trivially copyable");
  static_assert(std::atomic<std::uint64_t>::is_always_lock_free);

 public:
  static constexpr std::size_t kWords = detail::words_for<T>;
  /// Default retry bound: a write of a few hundred bytes takes well under a microsecond, so a
  /// reader that sees 64 collisions in a row is facing a dead or pathological writer.
  static constexpr int kDefaultRetries = 64;

  Seqlock() noexcept = default;
  Seqlock(const Seqlock&) = delete;
  Seqlock& operator=(const Seqlock&) = delete;

  /// Writer side. Only ONE thread may call write(). Wait-free, noexcept, no allocation.
  void write(const T& v) noexcept {
    const std::uint64_t s = seq_.load(std::memory_order_relaxed);
    seq_.store(s + 1, std::memory_order_relaxed);
    std::atomic_thread_fence(std::memory_order_release);
    detail::store_words(words_, v);
    seq_.store(s + 2, std::memory_order_release);
  }

  /// Reader side, any number of threads. Returns kOk with `out` a whole write, or kBusy after
  /// `max_retries` collisions (out unchanged), or kNoData if nothing was written yet.
  /// `retries_out` (optional) receives the number of retries used, for statistics.
  ReadStatus read(T& out, int max_retries = kDefaultRetries,
                  int* retries_out = nullptr) const noexcept {
    std::array<std::uint64_t, kWords> tmp{};
    for (int attempt = 0; attempt <= max_retries; ++attempt) {
      const std::uint64_t s1 = seq_.load(std::memory_order_acquire);
      if (s1 == 0) {
        if (retries_out) *retries_out = attempt;
        return ReadStatus::kNoData;
      }
      if (s1 & 1u) continue;
      for (std::size_t i = 0; i < kWords; ++i) tmp[i] = words_[i].load(std::memory_order_relaxed);
      std::atomic_thread_fence(std::memory_order_acquire);
      const std::uint64_t s2 = seq_.load(std::memory_order_relaxed);
      if (s1 == s2) {
        std::memcpy(static_cast<void*>(&out), tmp.data(), sizeof(T));  // T trivially copyable
        if (retries_out) *retries_out = attempt;
        return ReadStatus::kOk;
      }
    }
    if (retries_out) *retries_out = max_retries;
    return ReadStatus::kBusy;
  }

  /// Number of completed writes (sequence / 2). Readers use it to see new data.
  std::uint64_t generation() const noexcept {
    return seq_.load(std::memory_order_acquire) / 2;
  }

 private:
  alignas(64) std::atomic<std::uint64_t> seq_{0};
  std::array<std::atomic<std::uint64_t>, kWords> words_{};
};

}  // namespace wavecue::rt
