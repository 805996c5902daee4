// HIL: the SocketCAN transport over a real kernel vcan (vcan0), two sockets: classical and FD
// frames, filters, timestamps, one-syscall batches, error events, kernel drops, no allocation.
#include <gtest/gtest.h>

#include <cstring>

#include "support.hpp"
#include "alloc_counter.hpp"
#include "wavecue/can/socket.hpp"

namespace wavecue::can {
namespace {

using hil::mono_now;

Frame make(std::uint32_t id, std::initializer_list<std::uint8_t> bytes, bool ext = false) {
  Frame f;
  f.id = id;
  f.extended = ext;
  f.len = static_cast<std::uint8_t>(bytes.size());
  std::size_t i = 0;
  for (auto b : bytes) f.data[i++] = b;
  return f;
}

std::unique_ptr<CanSocket> must_open(const std::string& iface, const Options& o = {}) {
  OpenResult r = CanSocket::open_result(iface, o);
  EXPECT_TRUE(r) << r.message;
  return std::move(r.socket);
}

// Receives until `n` frames arrived or `timeout_s` passed.
int receive_n(CanSocket& s, Frame* out, int n, double timeout_s = 2.0) {
  int got = 0;
  const time_ns end = mono_now() + from_seconds(timeout_s);
  while (got < n && mono_now() < end) {
    const int r = s.receive_wait(out + got, n - got, 50 * kNsPerMs);
    if (r < 0) return r;
    got += r;
  }
  return got;
}

void expect_same(const Frame& a, const Frame& b) {
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(a.extended, b.extended);
  EXPECT_EQ(a.rtr, b.rtr);
  EXPECT_EQ(a.fd, b.fd);
  EXPECT_EQ(a.brs, b.brs);
  ASSERT_EQ(a.len, b.len);
  if (!a.rtr) {
    EXPECT_EQ(0, std::memcmp(a.data.data(), b.data.data(), a.len));
  }
}

TEST(CanTransport, ClassicalFramesRoundTrip) {
  auto tx = must_open("vcan0");
  auto rx = must_open("vcan0");
  ASSERT_TRUE(tx && rx);
  std::vector<Frame> sent;
  for (std::uint8_t len = 0; len <= 8; ++len) {
    Frame f;
    f.id = 0x100u + len;
    f.len = len;
    for (std::uint8_t i = 0; i < len; ++i) f.data[i] = static_cast<std::uint8_t>(0xA0 + i + len);
    sent.push_back(f);
  }
  sent.push_back(make(0x1ABCDEF0, {1, 2, 3}, true));  // 29-bit
  sent.push_back(make(0x7FF, {0xFF}));                // highest 11-bit id
  Frame r = make(0x123, {});
  r.rtr = true;
  r.len = 4;  // remote frame asking for 4 bytes
  sent.push_back(r);

  for (const Frame& f : sent) ASSERT_EQ(tx->send(f), 1) << "errno " << tx->stats().last_tx_errno;
  std::vector<Frame> got(sent.size() + 4);
  ASSERT_EQ(receive_n(*rx, got.data(), static_cast<int>(sent.size())), static_cast<int>(sent.size()));
  for (std::size_t i = 0; i < sent.size(); ++i) {
    SCOPED_TRACE(i);
    expect_same(got[i], sent[i]);
  }
  // Nothing more, and our own frames do not come back to the sender (receive_own = false).
  EXPECT_EQ(rx->receive(got.data(), 4), 0);
  EXPECT_EQ(tx->receive(got.data(), 4), 0);
  EXPECT_EQ(tx->stats().tx_frames, sent.size());
  EXPECT_EQ(rx->stats().rx_frames, sent.size());
}

TEST(CanTransport, FdFramesRoundTripAndClassicalSocketsRefuseThem) {
  Options fd;
  fd.fd = FdMode::required;
  auto tx = must_open("vcan0", fd);
  auto rx = must_open("vcan0", fd);
  Options classic;
  classic.fd = FdMode::off;
  auto rx_classic = must_open("vcan0", classic);
  ASSERT_TRUE(tx && rx && rx_classic);
  EXPECT_TRUE(tx->fd_enabled());
  EXPECT_FALSE(rx_classic->fd_enabled());

  const std::uint8_t lens[] = {0, 1, 8, 12, 16, 20, 24, 32, 48, 64};
  std::vector<Frame> sent;
  for (std::uint8_t len : lens) {
    Frame f;
    f.id = 0x300u + len;
    f.fd = true;
    f.brs = (len % 16) == 0;
    f.len = len;
    for (std::uint8_t i = 0; i < len; ++i) f.data[i] = static_cast<std::uint8_t>(i * 3 + len);
    sent.push_back(f);
  }
  sent.push_back(make(0x555, {9, 8, 7}));  // a classical frame on the same FD socket
  ASSERT_EQ(tx->send(sent.data(), static_cast<int>(sent.size())), static_cast<int>(sent.size()));
  std::vector<Frame> got(sent.size());
  ASSERT_EQ(receive_n(*rx, got.data(), static_cast<int>(sent.size())), static_cast<int>(sent.size()));
  for (std::size_t i = 0; i < sent.size(); ++i) {
    SCOPED_TRACE(i);
    expect_same(got[i], sent[i]);
  }
  // The kernel gives a classical socket only the classical frame.
  Frame c[4];
  ASSERT_EQ(receive_n(*rx_classic, c, 1), 1);
  expect_same(c[0], sent.back());
  EXPECT_EQ(rx_classic->receive(c, 4), 0);

  // A classical socket refuses to send an FD frame, before any system call, and counts it.
  const auto calls = rx_classic->stats().tx_calls;
  EXPECT_EQ(rx_classic->send(sent[3]), 0);
  EXPECT_EQ(rx_classic->stats().tx_invalid, 1u);
  EXPECT_EQ(rx_classic->stats().tx_calls, calls);
}

TEST(CanTransport, InvalidFramesAreRefusedAsAPrefixAndCounted) {
  auto tx = must_open("vcan0");
  auto rx = must_open("vcan0");
  Frame batch[5] = {make(0x10, {1}), make(0x11, {2}), make(0x12, {3}), make(0x13, {4}),
                    make(0x14, {5})};
  batch[2].len = 9;  // too long for classical
  EXPECT_EQ(tx->send(batch, 5), 2);
  const Stats s = tx->stats();
  EXPECT_EQ(s.tx_frames, 2u);
  EXPECT_EQ(s.tx_invalid, 1u);
  EXPECT_EQ(s.tx_aborted, 2u);
  Frame bad = make(0x800, {});  // 12-bit id in an 11-bit frame
  EXPECT_EQ(tx->send(bad), 0);
  Frame fdlen;
  fdlen.fd = true;
  fdlen.len = 13;  // not an FD length
  EXPECT_EQ(tx->send(fdlen), 0);
  EXPECT_EQ(tx->stats().tx_invalid, 3u);
  Frame got[8];
  EXPECT_EQ(receive_n(*rx, got, 2), 2);
  EXPECT_EQ(got[0].id, 0x10u);
  EXPECT_EQ(got[1].id, 0x11u);
  EXPECT_EQ(rx->receive(got, 8), 0);
}

TEST(CanTransport, KernelFiltersDropWhatDoesNotMatch) {
  Options o;
  o.filters = {Filter::exact(0x181), Filter::masked(0x200, 0x780), Filter::exact(0x1234567, true)};
  auto rx = must_open("vcan0", o);
  Options inv;
  inv.filters = {Filter{0x080, kMaxStandardId, false, true, true}};  // everything but SYNC
  auto rx_inv = must_open("vcan0", inv);
  Options none;
  none.receive_data = false;
  auto rx_none = must_open("vcan0", none);
  auto tx = must_open("vcan0");
  ASSERT_TRUE(rx && rx_inv && rx_none && tx);

  const Frame frames[] = {
      make(0x181, {1}),        // exact: pass
      make(0x182, {2}),        // no
      make(0x181, {3}, true),  // 29-bit 0x181: kind differs: no
      make(0x201, {4}),        // 0x200..0x27F: pass
      make(0x27F, {5}),        // pass
      make(0x281, {6}),        // no
      make(0x080, {}),         // SYNC: no (and the only one rx_inv does not get)
      make(0x1234567, {7}, true),  // pass
      make(0x567, {8}),        // 11-bit with the low bits of the 29-bit filter: no
  };
  const int n = static_cast<int>(std::size(frames));
  ASSERT_EQ(tx->send(frames, n), n);
  Frame got[16];
  const int k = receive_n(*rx, got, 4);
  ASSERT_EQ(k, 4);
  EXPECT_EQ(got[0].id, 0x181u);
  EXPECT_FALSE(got[0].extended);
  EXPECT_EQ(got[1].id, 0x201u);
  EXPECT_EQ(got[2].id, 0x27Fu);
  EXPECT_EQ(got[3].id, 0x1234567u);
  EXPECT_TRUE(got[3].extended);
  // A filtered-out id is never received: wait a little longer for stragglers.
  EXPECT_EQ(rx->receive_wait(got, 16, 200 * kNsPerMs), 0);

  ASSERT_EQ(receive_n(*rx_inv, got, n - 1), n - 1);
  for (int i = 0; i < n - 1; ++i) EXPECT_FALSE(got[i].id == 0x080u && !got[i].extended);
  EXPECT_EQ(rx_inv->receive_wait(got, 16, 100 * kNsPerMs), 0);
  EXPECT_EQ(rx_none->receive_wait(got, 16, 100 * kNsPerMs), 0);
}

TEST(CanTransport, ReceiveTimestampsAreKernelTimesMonotonicAndCloseToTheSend) {
  auto tx = must_open("vcan0");
  auto rx = must_open("vcan0");  // TimestampClock::monotonic by default
  Options ro;
  ro.clock = TimestampClock::realtime;
  auto rx_real = must_open("vcan0", ro);
  ASSERT_TRUE(tx && rx && rx_real);
  constexpr int kN = 100;
  time_ns t_send[kN];
  time_ns t_send_real[kN];
  for (int i = 0; i < kN; ++i) {
    t_send[i] = mono_now();
    t_send_real[i] = hil::real_now();
    ASSERT_EQ(tx->send(make(0x400, {static_cast<std::uint8_t>(i)})), 1);
    if (i % 10 == 0) usleep(2000);  // spread them out a little
  }
  const time_ns t_after = mono_now();
  Frame got[kN];
  Frame got_real[kN];
  ASSERT_EQ(receive_n(*rx, got, kN), kN);
  ASSERT_EQ(receive_n(*rx_real, got_real, kN), kN);
  // The offset REALTIME->MONOTONIC is measured at open() to within the time of three
  // clock_gettime calls (microseconds natively, ~0.3 ms inside user-mode-linux).
  const time_ns kTol = 2 * kNsPerMs + rx->clock_offset_uncertainty();
  std::printf("[info] realtime->monotonic offset uncertainty %.1f us\n",
              static_cast<double>(rx->clock_offset_uncertainty()) / 1e3);
  for (int i = 0; i < kN; ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(got[i].data[0], i);
    ASSERT_NE(got[i].rx_time, 0);
    EXPECT_GE(got[i].rx_time, t_send[i] - kTol);
    EXPECT_LE(got[i].rx_time, t_after + kTol);
    if (i + 1 < kN) {
      EXPECT_LT(got[i].rx_time, t_send[i + 1] + kTol);
    }
    if (i > 0) {
      EXPECT_GE(got[i].rx_time, got[i - 1].rx_time);
    }
    EXPECT_GE(got_real[i].rx_time, t_send_real[i] - 2 * kNsPerMs);
    if (i > 0) {
      EXPECT_GE(got_real[i].rx_time, got_real[i - 1].rx_time);
    }
    // Same kernel stamp, two clocks: they differ by the realtime-monotonic offset only.
    const time_ns off = got_real[i].rx_time - got[i].rx_time;
    const time_ns off0 = got_real[0].rx_time - got[0].rx_time;
    EXPECT_NEAR(static_cast<double>(off), static_cast<double>(off0), 1e3);
  }
  Options none;
  none.clock = TimestampClock::none;
  auto rx_none = must_open("vcan0", none);
  ASSERT_EQ(tx->send(make(0x401, {})), 1);
  ASSERT_EQ(receive_n(*rx_none, got, 1), 1);
  EXPECT_EQ(got[0].rx_time, 0);
}

TEST(CanTransport, BatchOf13FramesIsOneSyscallAndArrivesCompleteInOrder) {
  Options o;
  o.fd = FdMode::required;
  auto tx = must_open("vcan0", o);
  auto rx = must_open("vcan0", o);
  ASSERT_TRUE(tx && rx);
  // SYNC + 6 RPDOs + 6 more (a 13-frame cycle, FD payloads mixed in).
  Frame batch[13];
  batch[0] = make(0x080, {});
  for (int i = 1; i < 13; ++i) {
    Frame& f = batch[i];
    f.id = static_cast<std::uint32_t>(0x200 + i);
    f.fd = (i % 2) == 0;
    f.brs = f.fd;
    f.len = f.fd ? 12 : 8;
    for (int b = 0; b < f.len; ++b) f.data[static_cast<std::size_t>(b)] = static_cast<std::uint8_t>(i * 16 + b);
  }
  const auto calls0 = tx->stats().tx_calls;
  ASSERT_EQ(tx->send(batch, 13), 13);
  EXPECT_EQ(tx->stats().tx_calls - calls0, 1u) << "13 frames must go in ONE sendmmsg";
  Frame got[13];
  const auto rcalls0 = rx->stats().rx_calls;
  ASSERT_EQ(rx->receive_wait(got, 13, kNsPerS), 13) << "vcan loops back synchronously: all 13 queued";
  EXPECT_EQ(rx->stats().rx_calls - rcalls0, 1u) << "13 frames must come in ONE recvmmsg";
  for (int i = 0; i < 13; ++i) {
    SCOPED_TRACE(i);
    expect_same(got[i], batch[i]);
  }
}

TEST(CanTransport, ErrorFramesBecomeTypedEventsAndHonourTheErrorMask) {
  auto inj = must_open("vcan0");
  auto all = must_open("vcan0");  // error_mask = everything
  Options only_busoff;
  only_busoff.error_mask = err::kBusOff;
  auto busoff = must_open("vcan0", only_busoff);
  Options noerr;
  noerr.error_mask = 0;
  auto quiet = must_open("vcan0", noerr);
  ASSERT_TRUE(inj && all && busoff && quiet);

  std::array<std::uint8_t, 8> d{};
  d[1] = err::kCtrlTxPassive;
  d[6] = 130;  // tec
  d[7] = 7;    // rec
  ASSERT_EQ(inj->inject_error_frame(err::kController | err::kCounters, d), 1);
  ASSERT_EQ(inj->inject_error_frame(err::kBusOff, {}), 1);
  ASSERT_EQ(inj->inject_error_frame(err::kRestarted, {}), 1);
  d = {};
  d[1] = err::kCtrlRxWarning;
  ASSERT_EQ(inj->inject_error_frame(err::kController, d), 1);
  ASSERT_EQ(inj->send(make(0x701, {0x05})), 1);  // a data frame among them

  Frame f[8];
  ASSERT_EQ(receive_n(*all, f, 1), 1);  // the data frame only; error frames become events
  EXPECT_EQ(f[0].id, 0x701u);
  all->receive_wait(f, 8, 50 * kNsPerMs);
  CanEvent ev[8];
  ASSERT_EQ(all->take_events(ev, 8), 4);
  EXPECT_TRUE(ev[0].error_passive());
  EXPECT_EQ(ev[0].state(), ControllerState::passive);
  EXPECT_TRUE(ev[0].has_counters());
  EXPECT_EQ(ev[0].tx_error_count(), 130);
  EXPECT_EQ(ev[0].rx_error_count(), 7);
  EXPECT_NE(ev[0].time, 0);
  EXPECT_TRUE(ev[1].bus_off());
  EXPECT_EQ(ev[1].state(), ControllerState::bus_off);
  EXPECT_TRUE(ev[2].restarted());
  EXPECT_TRUE(ev[3].error_warning());
  EXPECT_EQ(ev[3].state(), ControllerState::warning);
  char text[96];
  describe(ev[0], text, sizeof text);
  EXPECT_STREQ(text, "error-passive tx (tec 130, rec 7)");
  describe(ev[1], text, sizeof text);
  EXPECT_STREQ(text, "bus-off");
  EXPECT_EQ(all->stats().rx_error_frames, 4u);

  busoff->receive_wait(f, 8, 50 * kNsPerMs);
  ASSERT_EQ(busoff->take_events(ev, 8), 1);
  EXPECT_TRUE(ev[0].bus_off());
  quiet->receive_wait(f, 8, 50 * kNsPerMs);
  EXPECT_EQ(quiet->pending_events(), 0);
  EXPECT_EQ(quiet->stats().rx_error_frames, 0u);
}

TEST(CanTransport, EventRingOverflowIsCounted) {
  auto inj = must_open("vcan0");
  Options o;
  o.event_capacity = 4;
  auto rx = must_open("vcan0", o);
  for (int i = 0; i < 10; ++i) ASSERT_EQ(inj->inject_error_frame(err::kBusError, {}), 1);
  Frame f[16];
  rx->receive_wait(f, 16, 100 * kNsPerMs);
  EXPECT_EQ(rx->pending_events(), 4);
  EXPECT_EQ(rx->stats().events_lost, 6u);
  EXPECT_EQ(rx->stats().rx_error_frames, 10u);
}

TEST(CanTransport, FramesTheKernelDropsOnAFullReceiveQueueAreCounted) {
  Options small;
  small.rcvbuf_bytes = 4096;  // the kernel doubles it and keeps a minimum; a few dozen frames
  auto rx = must_open("vcan0", small);
  auto tx = must_open("vcan0");
  ASSERT_TRUE(rx && tx);
  Frame batch[50];
  for (int i = 0; i < 50; ++i) batch[i] = make(0x600, {static_cast<std::uint8_t>(i)});
  int sent = 0;
  for (int k = 0; k < 20; ++k) sent += tx->send(batch, 50);  // 1000 frames, rx not reading
  ASSERT_EQ(sent, 1000);
  Frame got[64];
  int total = 0;
  for (int r; (r = rx->receive(got, 64)) > 0;) total += r;
  // The kernel reports its drop count with each queued frame (SO_RXQ_OVFL), as it stood when
  // that frame was queued: the frames queued before the drops say 0. One more frame, queued
  // after the drops, brings the full count (as candump learns it).
  ASSERT_EQ(tx->send(batch[0]), 1);
  ASSERT_EQ(receive_n(*rx, got, 1), 1);
  ++total;
  const Stats s = rx->stats();
  EXPECT_GT(s.rx_kernel_drops, 0u);
  EXPECT_EQ(static_cast<std::uint64_t>(total) + s.rx_kernel_drops, 1001u)
      << "every frame is either received or counted as dropped by the kernel";
  std::printf("[info] rcvbuf 4096: received %d of 1000, kernel dropped %llu\n", total,
              static_cast<unsigned long long>(s.rx_kernel_drops));
}

TEST(CanTransport, ReceiveWaitTimesOut) {
  Options o;
  o.filters = {Filter::exact(0x7EE)};
  auto rx = must_open("vcan0", o);
  Frame f[2];
  const time_ns t0 = mono_now();
  EXPECT_EQ(rx->receive_wait(f, 2, 100 * kNsPerMs), 0);
  const time_ns dt = mono_now() - t0;
  EXPECT_GE(dt, 95 * kNsPerMs);
  EXPECT_LT(dt, 2 * kNsPerS);
  EXPECT_EQ(rx->receive_wait(f, 2, 0), 0);  // 0 = do not wait
}

TEST(CanTransport, TenThousandFramesWithoutAllocation) {
  Options o;
  o.fd = FdMode::required;
  o.max_batch = 16;
  auto tx = must_open("vcan0", o);
  auto rx = must_open("vcan0", o);
  auto inj = must_open("vcan0");
  ASSERT_TRUE(tx && rx && inj);
  Frame batch[10];
  Frame got[16];
  CanEvent ev[4];
  std::uint64_t received = 0;
  int events = 0;
  test::AllocationCounter allocs;
  for (int cycle = 0; cycle < 1000; ++cycle) {
    for (int i = 0; i < 10; ++i) {
      Frame& f = batch[i];
      f.id = static_cast<std::uint32_t>(0x180 + i);
      f.fd = (i & 1) != 0;
      f.len = f.fd ? 16 : 8;
      f.data[0] = static_cast<std::uint8_t>(cycle);
    }
    if (tx->send(batch, 10) != 10) break;
    if (cycle % 250 == 0) inj->inject_error_frame(err::kController, {0, err::kCtrlRxWarning});
    for (int r; (r = rx->receive(got, 16)) > 0;) received += static_cast<std::uint64_t>(r);
    events += rx->take_events(ev, 4);
    (void)rx->stats();
  }
  EXPECT_EQ(allocs.allocations(), 0u) << "send/receive/events must not allocate";
  EXPECT_EQ(received, 10000u);
  EXPECT_EQ(events, 4);
  EXPECT_EQ(tx->stats().tx_frames, 10000u);
  EXPECT_EQ(tx->stats().tx_calls, 1000u);
}

}  // namespace
}  // namespace wavecue::can
