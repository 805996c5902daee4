// wavecue-bench-syscalls [IFACE]: measures what system calls and CAN batches cost in the kernel
// it runs in (natively, or inside user-mode-linux where every system call goes through
// ptrace). Prints one JSON object; docs/hil_bench.md quotes its figures. Not a test: the
// numbers depend on the machine and its load.
#include <sys/syscall.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "wavecue/can/socket.hpp"

namespace {

using wavecue::time_ns;

time_ns now() {
  struct timespec ts {};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<time_ns>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

template <class F>
double per_call_us(int n, F f) {
  const time_ns t0 = now();
  for (int i = 0; i < n; ++i) f(i);
  return static_cast<double>(now() - t0) / n / 1e3;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace wavecue::can;
  const std::string iface = argc > 1 ? argv[1] : "vcan0";
  const int n = 2000;
  std::printf("{\n");
  std::printf("  \"getppid_us\": %.2f,\n",
              per_call_us(n, [](int) { syscall(SYS_getppid); }));
  std::printf("  \"clock_gettime_us\": %.2f,\n", per_call_us(n, [](int) { (void)now(); }));

  Options o;
  o.fd = FdMode::auto_;
  OpenResult tx = CanSocket::open_result(iface, o);
  OpenResult rx = CanSocket::open_result(iface, o);
  if (!tx || !rx) {
    std::printf("  \"error\": \"%s\"\n}\n", (tx ? rx : tx).message.c_str());
    return 2;
  }
  Frame f[13];
  for (int i = 0; i < 13; ++i) {
    f[i].id = static_cast<std::uint32_t>(0x200 + i);
    f[i].len = 8;
  }
  Frame got[64];
  auto drain = [&] {
    while (rx.socket->receive(got, 64) > 0) {
    }
  };
  const int m = 500;
  double one = per_call_us(m, [&](int) { tx.socket->send(f, 1); });
  drain();
  double seven_single = per_call_us(m, [&](int) {
    for (int i = 0; i < 7; ++i) tx.socket->send(&f[i], 1);
  });
  drain();
  double seven = per_call_us(m, [&](int) { tx.socket->send(f, 7); });
  drain();
  double thirteen = per_call_us(m, [&](int) { tx.socket->send(f, 13); });
  drain();
  double recv13 = 0;
  {
    time_ns acc = 0;
    for (int i = 0; i < m; ++i) {
      tx.socket->send(f, 13);
      const time_ns t0 = now();
      rx.socket->receive(got, 64);
      acc += now() - t0;
    }
    recv13 = static_cast<double>(acc) / m / 1e3;
  }
  drain();
  std::printf("  \"send_1_frame_us\": %.2f,\n", one);
  std::printf("  \"send_7_frames_one_call_each_us\": %.2f,\n", seven_single);
  std::printf("  \"sendmmsg_7_frames_us\": %.2f,\n", seven);
  std::printf("  \"sendmmsg_13_frames_us\": %.2f,\n", thirteen);
  std::printf("  \"recvmmsg_13_frames_us\": %.2f,\n", recv13);

  // A 1 kHz cycle as the CANopen master runs it: sleep to the next ms (absolute), one
  // sendmmsg of SYNC + 6 RPDOs, one recvmmsg. Count late wake-ups (> 500 us late).
  const int cycles = 2000;
  std::vector<time_ns> late(cycles);
  struct timespec next {};
  clock_gettime(CLOCK_MONOTONIC, &next);
  time_ns work_acc = 0;
  long skipped = 0;
  for (int c = 0; c < cycles; ++c) {
    next.tv_nsec += 1'000'000;
    if (next.tv_nsec >= 1'000'000'000) {
      next.tv_nsec -= 1'000'000'000;
      ++next.tv_sec;
    }
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
    const time_ns woke = now();
    late[static_cast<std::size_t>(c)] =
        woke - (static_cast<time_ns>(next.tv_sec) * 1'000'000'000 + next.tv_nsec);
    tx.socket->send(f, 7);
    rx.socket->receive(got, 64);
    const time_ns done = now();
    work_acc += done - woke;
    // Skip policy: if we fell more than a period behind, restart the schedule from now
    // (otherwise one stall makes every later cycle "late").
    const time_ns next_ns = static_cast<time_ns>(next.tv_sec) * 1'000'000'000 + next.tv_nsec;
    if (done - next_ns > 1'000'000) {
      ++skipped;
      next.tv_sec = static_cast<time_t>(done / 1'000'000'000);
      next.tv_nsec = static_cast<long>(done % 1'000'000'000);
    }
  }
  std::vector<time_ns> s = late;
  std::sort(s.begin(), s.end());
  const auto late_count = std::count_if(late.begin(), late.end(), [](time_ns l) { return l > 500'000; });
  std::printf("  \"cycle_1khz\": {\"cycles\": %d, \"work_us_mean\": %.1f, \"wake_late_us_p50\": %.1f, "
              "\"p99\": %.1f, \"max\": %.1f, \"late_over_500us\": %ld, \"restarts_after_overrun\": %ld},\n",
              cycles, static_cast<double>(work_acc) / cycles / 1e3,
              static_cast<double>(s[s.size() / 2]) / 1e3,
              static_cast<double>(s[s.size() * 99 / 100]) / 1e3,
              static_cast<double>(s.back()) / 1e3, static_cast<long>(late_count), skipped);
  const Stats st = tx.socket->stats();
  std::printf("  \"tx_frames\": %llu, \"tx_failures\": %llu\n}\n",
              static_cast<unsigned long long>(st.tx_frames),
              static_cast<unsigned long long>(st.tx_enobufs + st.tx_eagain + st.tx_netdown +
                                              st.tx_invalid + st.tx_other));
  return 0;
}
