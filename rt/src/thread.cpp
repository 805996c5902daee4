#include "wavecue/rt/thread.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>

namespace wavecue::rt {
namespace {

std::atomic<bool> g_warned_fifo{false};
std::atomic<bool> g_warned_affinity{false};

bool first_time(std::atomic<bool>& flag) {
  bool expected = false;
  return flag.compare_exchange_strong(expected, true);
}

}  // namespace

time_ns monotonic_now() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<time_ns>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
}

time_ns MonotonicClock::now() const noexcept { return monotonic_now(); }

void MonotonicClock::sleep_until(time_ns t) const noexcept {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t / kNsPerS);
  ts.tv_nsec = static_cast<long>(t % kNsPerS);
  // Bounded: EINTR is the only retryable error; a handful of signals per cycle at most.
  for (int i = 0; i < 16; ++i) {
    const int rc = clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
    if (rc != EINTR) return;
  }
}

ProcessStatus prepare_process() noexcept {
  ProcessStatus st;
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
    st.memlocked = true;
    return st;
  }
  const int err = errno;
  rlimit rl{};
  getrlimit(RLIMIT_MEMLOCK, &rl);
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s (RLIMIT_MEMLOCK %llu KiB)", std::strerror(err),
                static_cast<unsigned long long>(rl.rlim_cur / 1024));
  st.memlock_error = buf;
  std::fprintf(stderr,
               "wavecue: real-time: mlockall refused: %s; memory is NOT locked, page faults "
               "may stall the RT threads (raise LimitMEMLOCK / ulimit -l, see docs/rig.md)\n",
               buf);
  return st;
}

void prefault_stack(std::size_t bytes) noexcept {
  // alloca: the pages below the current frame, where the loop's frames will live.
  constexpr std::size_t kMax = 1024 * 1024;
  if (bytes > kMax) bytes = kMax;
  volatile unsigned char* p = static_cast<volatile unsigned char*>(__builtin_alloca(bytes));
  for (std::size_t i = 0; i < bytes; i += 4096) p[i] = 0;
  if (bytes) p[bytes - 1] = 0;
}

void apply_thread_config(const ThreadConfig& cfg, ThreadStatus& st) noexcept {
  const pthread_t self = pthread_self();
  std::string nm = cfg.name.substr(0, 15);
  pthread_setname_np(self, nm.c_str());
  if (cfg.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cfg.cpu, &set);
    const int rc = pthread_setaffinity_np(self, sizeof set, &set);
    st.pinned.store(rc == 0);
    if (rc != 0 && first_time(g_warned_affinity))
      std::fprintf(stderr,
                "wavecue: real-time: thread '%s' cannot be pinned to core %d (%s); threads run "
                "unpinned\n",
                cfg.name.c_str(), cfg.cpu, std::strerror(rc));
  }
  if (cfg.priority > 0) {
    sched_param sp{};
    sp.sched_priority = cfg.priority;
    const int rc = pthread_setschedparam(self, SCHED_FIFO, &sp);
    st.fifo.store(rc == 0);
    if (rc != 0 && first_time(g_warned_fifo))
      std::fprintf(stderr,
                "wavecue: real-time: SCHED_FIFO refused for '%s' (priority %d: %s; needs "
                "CAP_SYS_NICE or LimitRTPRIO, see docs/rig.md); ALL threads run at normal "
                "priority, so timing figures are not real-time figures\n",
                cfg.name.c_str(), cfg.priority, std::strerror(rc));
  }
  st.cpu_seen.store(sched_getcpu());
}

void PeriodicThread::start(const ThreadConfig& cfg, CycleFn fn, time_ns t0) {
  stop();
  cfg_ = cfg;
  fn_ = std::move(fn);
  stop_.store(false);
  thread_ = std::thread([this, t0] { body(t0); });
}

void PeriodicThread::stop() noexcept {
  stop_.store(true, std::memory_order_relaxed);
  if (thread_.joinable()) thread_.join();
}

void PeriodicThread::body(time_ns t0) noexcept {
  apply_thread_config(cfg_, status_);
  prefault_stack(cfg_.prefault_stack_bytes);
  status_.running.store(true);
  MonotonicClock clock;
  CycleScheduler sched(cfg_.period, cfg_.policy, cfg_.max_catch_up);
  run_periodic(
      clock, sched, stats_, [this](const CycleInfo& c) { fn_(c); },
      [this] { return stop_.load(std::memory_order_relaxed); }, t0);
  status_.running.store(false);
}

}  // namespace wavecue::rt
