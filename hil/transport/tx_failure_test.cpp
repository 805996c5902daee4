// HIL: transmit failures are provoked for real in the kernel and counted, never dropped
// silently. What vcan can and cannot do (found out here, docs/can_transport.md):
//  * vcan has no transmit queue (qdisc "noqueue") and loops every frame back synchronously,
//    so a tiny txqueuelen alone never fills anything: no ENOBUFS, however fast we send.
//  * A real CAN controller stops its queue while a frame is on the wire; its qdisc (pfifo_fast,
//    txqueuelen 10) then fills and dev_queue_xmit() returns NET_XMIT_DROP = ENOBUFS. We give
//    vcan1 the same behaviour with a token-bucket qdisc (tc tbf: a slow "bus") whose queue
//    limit is a few frames: the very kernel path that returns ENOBUFS on real hardware.
//  * A socket whose send buffer (SO_SNDBUF) is full of frames still queued returns EAGAIN
//    (non-blocking): provoked with a small SO_SNDBUF in front of the same slow qdisc.
//  * An interface that goes down under an open socket: ENETDOWN.
#include <gtest/gtest.h>

#include <cerrno>

#include "support.hpp"
#include "wavecue/can/socket.hpp"

namespace wavecue::can {
namespace {

std::uint64_t failures(const Stats& s) {
  return s.tx_enobufs + s.tx_eagain + s.tx_netdown + s.tx_invalid + s.tx_other + s.tx_aborted;
}

class TxFailure : public ::testing::Test {
 protected:
  void SetUp() override {
    txqlen_ = hil::sh_out("cat /sys/class/net/vcan1/tx_queue_len");
    while (!txqlen_.empty() && (txqlen_.back() == '\n')) txqlen_.pop_back();
    ASSERT_FALSE(txqlen_.empty()) << "no vcan1: run inside hil/bench/run-in-bench.sh";
  }
  void TearDown() override {
    hil::sh("tc qdisc del dev vcan1 root 2>/dev/null");
    hil::sh("ip link set vcan1 txqueuelen " + txqlen_ + " && ip link set vcan1 up");
  }
  // Sends `total` frames in batches of 64 without anybody reading; returns frames accepted.
  static std::uint64_t burst(CanSocket& tx, int total) {
    Frame b[64];
    for (int i = 0; i < 64; ++i) {
      b[i].id = 0x500;
      b[i].len = 8;
    }
    std::uint64_t ok = 0;
    for (int sent = 0; sent < total; sent += 64) {
      for (int i = 0; i < 64; ++i) b[i].data[0] = static_cast<std::uint8_t>(sent + i);
      ok += static_cast<std::uint64_t>(tx.send(b, std::min(64, total - sent)));
    }
    return ok;
  }
  std::string txqlen_;
};

TEST_F(TxFailure, PlainVcanWithTxqueuelen1NeverFillsAndEverythingIsAccounted) {
  ASSERT_EQ(hil::sh("ip link set vcan1 txqueuelen 1"), 0);
  auto tx = CanSocket::open("vcan1");
  auto rx = CanSocket::open("vcan1");  // a listener that does not read: its queue overflows
  const std::uint64_t ok = burst(*tx, 5000);
  const Stats s = tx->stats();
  EXPECT_EQ(s.tx_frames, ok);
  EXPECT_EQ(s.tx_frames + failures(s), 5000u) << "every frame sent or counted";
  std::printf("[info] vcan1 noqueue txqueuelen 1, 5000 frames: sent %llu enobufs %llu eagain %llu\n",
              static_cast<unsigned long long>(s.tx_frames),
              static_cast<unsigned long long>(s.tx_enobufs),
              static_cast<unsigned long long>(s.tx_eagain));
  EXPECT_EQ(s.tx_enobufs, 0u) << "vcan loops back synchronously: no queue to fill";
  // A plain FIFO qdisc of one packet in front of vcan does not fill either: vcan never
  // stops its queue, so each packet leaves the qdisc as soon as it enters.
  ASSERT_EQ(hil::sh("tc qdisc add dev vcan1 root pfifo limit 1"), 0);
  burst(*tx, 2000);
  EXPECT_EQ(tx->stats().tx_enobufs, 0u);
  EXPECT_EQ(tx->stats().tx_frames + failures(tx->stats()), 7000u);
}

TEST_F(TxFailure, FullTransmitQueueGivesEnobufsCountedPerFrame) {
  // A 20 kbit/s "bus" with room for ~10 queued 16-byte frames (limit in bytes).
  ASSERT_EQ(hil::sh("tc qdisc add dev vcan1 root tbf rate 20kbit burst 100 limit 160"), 0)
      << "tc/tbf missing (sch_tbf module, iproute2)";
  auto tx = CanSocket::open("vcan1");
  Options ro;
  ro.rcvbuf_bytes = 1 << 20;
  auto rx = CanSocket::open("vcan1", ro);
  Frame b[64];
  for (int i = 0; i < 64; ++i) {
    b[i].id = 0x510;
    b[i].len = 8;
    b[i].data[0] = static_cast<std::uint8_t>(i);
  }
  // One batch: the kernel takes a prefix (the bucket's burst plus the queue), then ENOBUFS.
  const int k = tx->send(b, 64);
  const Stats s = tx->stats();
  std::printf("[info] tbf limit 160 B: one batch of 64 -> %d accepted, %llu ENOBUFS, %llu calls\n",
              k, static_cast<unsigned long long>(s.tx_enobufs),
              static_cast<unsigned long long>(s.tx_calls));
  ASSERT_LT(k, 64);
  EXPECT_GT(k, 0);
  EXPECT_EQ(s.tx_enobufs, static_cast<std::uint64_t>(64 - k)) << "each unsent frame counted once";
  EXPECT_EQ(s.last_tx_errno, ENOBUFS);
  EXPECT_EQ(s.tx_frames, static_cast<std::uint64_t>(k));
  EXPECT_EQ(s.tx_frames + failures(s), 64u);
  // Exactly the accepted prefix reaches the bus, in order, once the slow bus drains it.
  Frame got[64];
  int n = 0;
  const time_ns end = hil::mono_now() + 10 * kNsPerS;
  while (n < k && hil::mono_now() < end) {
    const int r = rx->receive_wait(got + n, 64 - n, 100 * kNsPerMs);
    ASSERT_GE(r, 0);
    n += r;
  }
  ASSERT_EQ(n, k);
  for (int i = 0; i < k; ++i) EXPECT_EQ(got[i].data[0], i);
  EXPECT_EQ(rx->receive_wait(got, 64, 200 * kNsPerMs), 0);
  // Many batches: the counters keep adding up.
  burst(*tx, 640);
  const Stats s2 = tx->stats();
  EXPECT_GT(s2.tx_enobufs, s.tx_enobufs);
  EXPECT_EQ(s2.tx_frames + failures(s2), 704u);
}

TEST_F(TxFailure, FullSocketSendBufferGivesEagain) {
  // A slow bus with a long queue: frames stay charged to the sender's socket while queued.
  ASSERT_EQ(hil::sh("tc qdisc add dev vcan1 root tbf rate 10kbit burst 100 limit 1000000"), 0);
  Options o;
  o.sndbuf_bytes = 1;  // the kernel raises it to its minimum (SOCK_MIN_SNDBUF, ~4.5 KiB)
  auto tx = CanSocket::open("vcan1", o);
  const int k = tx->send([] {
    static Frame b[64];
    for (int i = 0; i < 64; ++i) { b[i].id = 0x520; b[i].len = 8; }
    return b;
  }(), 64);
  const Stats s = tx->stats();
  std::printf("[info] SO_SNDBUF minimum: one batch of 64 -> %d accepted, %llu EAGAIN\n", k,
              static_cast<unsigned long long>(s.tx_eagain));
  ASSERT_LT(k, 64);
  EXPECT_EQ(s.tx_eagain, static_cast<std::uint64_t>(64 - k));
  EXPECT_EQ(s.last_tx_errno, EAGAIN);
  EXPECT_EQ(s.tx_enobufs, 0u);
  EXPECT_EQ(s.tx_frames + failures(s), 64u);
}

TEST_F(TxFailure, InterfaceDownUnderAnOpenSocketGivesEnetdown) {
  auto tx = CanSocket::open("vcan1");
  ASSERT_EQ(hil::sh("ip link set vcan1 down"), 0);
  Frame f[3];
  EXPECT_EQ(tx->send(f, 3), 0);
  EXPECT_EQ(tx->stats().tx_netdown, 3u);
  EXPECT_EQ(tx->stats().last_tx_errno, ENETDOWN);
  ASSERT_EQ(hil::sh("ip link set vcan1 up"), 0);
  EXPECT_EQ(tx->send(f, 3), 3);
}

}  // namespace
}  // namespace wavecue::can
