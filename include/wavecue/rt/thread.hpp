#pragma once
// A periodic real-time thread: pinned to a core (pthread_setaffinity_np), SCHED_FIFO at a
// priority from config, stack prefaulted, woken by clock_nanosleep(TIMER_ABSTIME) on
// CLOCK_MONOTONIC on an absolute grid (rt/cycle.hpp for the late-cycle policy). The process
// calls prepare_process() once first (mlockall(MCL_CURRENT|MCL_FUTURE)).
//
// Where the machine refuses (a container, no CAP_SYS_NICE / RLIMIT_RTPRIO, RLIMIT_MEMLOCK too
// small, a core that does not exist) the refusal is printed ONCE per kind for the whole process
// and the thread runs with what it has; what it got is in status() for `ctl status`.

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <thread>

#include "wavecue/core/conventions.hpp"
#include "wavecue/rt/cycle.hpp"
#include "wavecue/rt/timing.hpp"

namespace wavecue::rt {

struct ThreadConfig {
  std::string name = "rt";       // thread name (15 chars shown by ps/top)
  int cpu = -1;                  // core to pin to; -1 = not pinned
  int priority = 0;              // SCHED_FIFO priority 1..99; 0 = SCHED_OTHER
  time_ns period = kNsPerMs;
  LatePolicy policy = LatePolicy::kSkip;
  int max_catch_up = 5;
  std::size_t prefault_stack_bytes = 256 * 1024;
};

/// What a thread actually got from the OS.
struct ThreadStatus {
  std::atomic<bool> running{false};
  std::atomic<bool> fifo{false};     // SCHED_FIFO granted
  std::atomic<bool> pinned{false};   // affinity set
  std::atomic<int> cpu_seen{-1};     // sched_getcpu() at start
};

struct ProcessStatus {
  bool memlocked = false;
  std::string memlock_error;   // empty when locked
};

/// mlockall(MCL_CURRENT|MCL_FUTURE); prints one line if refused. Call once before threads.
ProcessStatus prepare_process() noexcept;

/// Monotonic clock and absolute sleep, the real ones (the loop template takes any clock).
struct MonotonicClock {
  time_ns now() const noexcept;
  void sleep_until(time_ns t) const noexcept;  // clock_nanosleep TIMER_ABSTIME, EINTR-safe
};
time_ns monotonic_now() noexcept;

class PeriodicThread {
 public:
  using CycleFn = std::function<void(const CycleInfo&)>;

  PeriodicThread() = default;
  ~PeriodicThread() { stop(); }
  PeriodicThread(const PeriodicThread&) = delete;
  PeriodicThread& operator=(const PeriodicThread&) = delete;

  /// Starts the thread. `fn` is called once per cycle on the thread; it must be noexcept in
  /// spirit (an escaping exception terminates the process: RT code reports by return values).
  /// `t0` is the grid origin on CLOCK_MONOTONIC (first deadline t0 + period; 0 = now); two
  /// threads given origins half a period apart interleave on one core.
  void start(const ThreadConfig& cfg, CycleFn fn, time_ns t0 = 0);
  /// Asks the loop to end after the current cycle and joins. Idempotent.
  void stop() noexcept;

  const TimingStats& stats() const noexcept { return stats_; }
  const ThreadStatus& status() const noexcept { return status_; }
  const ThreadConfig& config() const noexcept { return cfg_; }

 private:
  void body(time_ns t0) noexcept;
  ThreadConfig cfg_;
  CycleFn fn_;
  TimingStats stats_;
  ThreadStatus status_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

/// Applies affinity and SCHED_FIFO to the calling thread; reports refusals once per process.
/// Returns what was granted. Used by PeriodicThread and by the plain reference loop.
void apply_thread_config(const ThreadConfig& cfg, ThreadStatus& st) noexcept;
/// Touches `bytes` of stack so that the pages are resident (with mlockall, they stay).
void prefault_stack(std::size_t bytes) noexcept;

}  // namespace wavecue::rt
