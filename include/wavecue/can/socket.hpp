#pragma once
// SocketCAN transport: one CAN_RAW socket bound to one named interface (can0, vcan0, vxcan0).
//
// Written by hand on the kernel API (socket(PF_CAN, SOCK_RAW, CAN_RAW), setsockopt, sendmmsg,
// recvmmsg): SocketCAN *is* the kernel API and Debian packages no C++ wrapper for it.
//
// Real-time rules (docs/can_transport.md):
//   * open() may allocate (it sizes every buffer once, from Options::max_batch); send(),
//     receive(), receive_wait(), take_events(), stats() never allocate, never throw, never lock.
//   * the socket is non-blocking: send() never waits; receive() returns what is queued;
//     receive_wait() blocks in poll() for at most its timeout.
//   * a batch is ONE system call: send() of n <= max_batch frames is one sendmmsg(), receive()
//     of up to max frames one recvmmsg(). Inside user-mode-linux every system call costs
//     50-100 us, so the CANopen master sends SYNC + 6 RPDOs in one send().
//   * every frame that is not sent is counted in exactly one Stats::tx_* failure counter, by
//     errno class; nothing is dropped silently. Frames the kernel dropped on receive (our
//     queue was full) are counted from SO_RXQ_OVFL.
//
// One CanSocket is used by one thread at a time (no internal locking).

#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "wavecue/can/frame.hpp"
#include "wavecue/core/conventions.hpp"

namespace wavecue::can {

/// A kernel receive filter (struct can_filter): a frame passes when
/// (frame_id & mask) == (id & mask), compared with the EFF/RTR flags as below.
struct Filter {
  std::uint32_t id = 0;
  std::uint32_t mask = kMaxStandardId;  // which id bits must match
  bool extended = false;   // filter applies to 29-bit ids (else 11-bit ids)
  bool match_kind = true;  // also require the frame's kind (11/29-bit) to be `extended`
  bool invert = false;     // CAN_INV_FILTER: pass everything that does NOT match

  /// Exactly this 11-bit (or 29-bit) id.
  static Filter exact(std::uint32_t id_, bool extended_ = false) {
    return Filter{id_, extended_ ? kMaxExtendedId : kMaxStandardId, extended_, true, false};
  }
  /// Ids whose bits under `mask_` equal those of `id_` (e.g. 0x180 / 0x780 = all TPDO1).
  static Filter masked(std::uint32_t id_, std::uint32_t mask_, bool extended_ = false) {
    return Filter{id_, mask_, extended_, true, false};
  }
};

enum class FdMode : std::uint8_t {
  off,       // classical frames only (an FD frame to send is refused, counted tx_invalid)
  auto_,     // FD if the interface MTU is 72 (CANFD_MTU), else classical
  required,  // open() fails unless the interface is FD-capable (MTU 72)
};

enum class TimestampClock : std::uint8_t {
  none,       // no timestamps (rx_time = 0)
  realtime,   // the kernel's own stamp (SO_TIMESTAMPNS is CLOCK_REALTIME)
  monotonic,  // the kernel's stamp moved to CLOCK_MONOTONIC by an offset measured at open()
              // and at each resync_clock() (the project's convention: time on CLOCK_MONOTONIC)
};

struct Options {
  FdMode fd = FdMode::auto_;
  std::vector<Filter> filters;       // kernel receive filters; empty = receive every data frame
  bool receive_data = true;          // false: no data frames at all (a send-only socket)
  std::uint32_t error_mask = err::kAll;  // error classes received as CanEvents (0 = none)
  bool loopback = true;              // CAN_RAW_LOOPBACK: other local sockets see our frames
  bool receive_own = false;          // CAN_RAW_RECV_OWN_MSGS: we see our own frames
  TimestampClock clock = TimestampClock::monotonic;
  int max_batch = 64;                // frames per send()/receive() call (buffers sized once)
  int event_capacity = 64;           // error events kept until take_events(); more are counted
  int sndbuf_bytes = 0;              // SO_SNDBUF (0 = kernel default)
  int rcvbuf_bytes = 0;              // SO_RCVBUF (0 = kernel default)
  bool require_up = true;            // open() fails if the interface is administratively down
};

/// Why open() failed. Each comes with one message naming the interface and what to do.
enum class OpenError : std::uint8_t {
  none,
  no_can_support,     // socket(PF_CAN) refused: kernel without CAN (modprobe can can-raw)
  no_such_interface,  // no interface of that name (ip link add dev vcan0 type vcan)
  not_can,            // the interface exists but is not a CAN device (e.g. lo, eth0)
  permission_denied,  // EPERM/EACCES: CAN_RAW needs no privilege, so a sandbox/LSM refuses it
  fd_not_supported,   // FdMode::required but MTU is 16 (ip link set vcan0 mtu 72)
  interface_down,     // require_up and the interface is down (ip link set vcan0 up)
  bad_options,        // max_batch/event_capacity out of range, filter invalid
  system,             // any other failure of a system call (errno in the message)
};

/// Counters since open(). Every frame given to send() ends in exactly one of tx_frames or a
/// tx failure counter: n_given = tx_frames + tx_enobufs + tx_eagain + tx_netdown +
/// tx_invalid + tx_other + tx_aborted.
struct Stats {
  std::uint64_t tx_frames = 0;     // accepted by the kernel
  std::uint64_t tx_calls = 0;      // sendmmsg() system calls
  std::uint64_t tx_enobufs = 0;    // ENOBUFS: the device's transmit queue (qdisc) is full
  std::uint64_t tx_eagain = 0;     // EAGAIN/EWOULDBLOCK: this socket's send buffer is full
  std::uint64_t tx_netdown = 0;    // ENETDOWN/ENXIO/ENODEV: interface down or gone
  std::uint64_t tx_invalid = 0;    // refused before the system call (Frame::valid() false, FD
                                   // on a classical socket, batch > max_batch) or EINVAL/EMSGSIZE
  std::uint64_t tx_other = 0;      // any other errno (see last_tx_errno)
  std::uint64_t tx_aborted = 0;    // not attempted: after an invalid frame in the same batch
  int last_tx_errno = 0;           // errno of the latest tx failure (0 = none yet)

  std::uint64_t rx_frames = 0;        // data frames returned by receive()
  std::uint64_t rx_calls = 0;         // recvmmsg() system calls
  std::uint64_t rx_error_frames = 0;  // CAN error frames received (turned into CanEvents)
  std::uint64_t rx_kernel_drops = 0;  // dropped by the kernel: our receive queue was full
                                      // (SO_RXQ_OVFL counter, as candump's "DROPPED" message)
  std::uint64_t rx_malformed = 0;     // datagram of unexpected size or truncated (MSG_TRUNC)
  std::uint64_t rx_errors = 0;        // recvmmsg()/poll() failures other than EAGAIN
  int last_rx_errno = 0;
  std::uint64_t events_lost = 0;      // error events dropped: event ring full
};

class CanSocket;

/// What open_result() gives back: a socket, or the reason and a one-line message.
struct OpenResult {
  std::unique_ptr<CanSocket> socket;  // null on failure
  OpenError error = OpenError::none;
  int sys_errno = 0;
  std::string message;  // "CAN interface 'vcan9' does not exist: create it with ..."
  explicit operator bool() const { return socket != nullptr; }
};

/// Thrown by CanSocket::open() (what() is OpenResult::message); a std::runtime_error, so
/// the `wavecue` tool prints the one line and exits non-zero.
class CanOpenError : public std::runtime_error {
 public:
  CanOpenError(OpenError e, const std::string& msg) : std::runtime_error(msg), error_(e) {}
  OpenError error() const noexcept { return error_; }

 private:
  OpenError error_;
};

class CanSocket {
 public:
  /// Opens and binds a CAN_RAW socket on `iface`. Never throws; see OpenResult.
  static OpenResult open_result(const std::string& iface, const Options& opt = {});
  /// Same, but throws CanOpenError with the one-line message on failure.
  static std::unique_ptr<CanSocket> open(const std::string& iface, const Options& opt = {});

  ~CanSocket();
  CanSocket(const CanSocket&) = delete;
  CanSocket& operator=(const CanSocket&) = delete;

  /// Sends frames[0..n) in order with ONE sendmmsg() (n <= max_batch). Returns how many the
  /// kernel accepted: always a prefix frames[0..k). Frames k..n are counted in Stats by
  /// cause; the caller decides whether to retry. Never blocks, never allocates.
  int send(const Frame* frames, int n) noexcept;
  int send(const Frame& f) noexcept { return send(&f, 1); }

  /// Takes up to `max` queued data frames (ONE recvmmsg(), max clipped to max_batch) into
  /// out[0..k) in arrival order and returns k (0 if nothing is queued, -1 on a system error,
  /// counted). Error frames met on the way go to the event ring (take_events()). Non-blocking.
  int receive(Frame* out, int max) noexcept;

  /// Waits up to `timeout` (0 = don't wait, < 0 = forever) for the socket to become readable,
  /// then receive(). Returns frames received (0 on timeout), -1 on error.
  int receive_wait(Frame* out, int max, time_ns timeout) noexcept;

  /// Moves up to `max` pending error events into out; returns how many.
  int take_events(CanEvent* out, int max) noexcept;
  int pending_events() const noexcept;

  /// Sends one CAN error frame onto the interface, as a CAN controller's driver would.
  /// For benches on vcan/vxcan only (fault injection: "this drive went bus-off"); real
  /// controllers make their own. Counted like send().
  int inject_error_frame(std::uint32_t error_class, const std::array<std::uint8_t, 8>& data)
      noexcept;

  /// Re-measures the REALTIME -> MONOTONIC offset used for TimestampClock::monotonic (two
  /// clock_gettime calls). Call it outside the cycle, e.g. once a second from a slow thread
  /// that owns this socket, or never if the wall clock is not stepped.
  void resync_clock() noexcept;
  /// How far the REALTIME -> MONOTONIC offset may be off (half the narrowest bracket of the
  /// last resync_clock(); 0 unless TimestampClock::monotonic).
  time_ns clock_offset_uncertainty() const noexcept { return offset_uncertainty_; }

  Stats stats() const noexcept { return stats_; }
  const std::string& interface_name() const noexcept { return iface_; }
  int interface_index() const noexcept { return ifindex_; }
  bool fd_enabled() const noexcept { return fd_enabled_; }
  int max_batch() const noexcept { return max_batch_; }
  /// The file descriptor, for a caller's own poll/epoll over several sockets.
  int native_handle() const noexcept { return fd_; }

 private:
  CanSocket() = default;
  struct Buffers;  // the fixed arrays for sendmmsg/recvmmsg (allocated once in open)

  int fd_ = -1;
  int ifindex_ = 0;
  std::string iface_;
  bool fd_enabled_ = false;
  int max_batch_ = 0;
  TimestampClock clock_ = TimestampClock::none;
  time_ns real_minus_mono_ = 0;
  time_ns offset_uncertainty_ = 0;
  std::unique_ptr<Buffers> buf_;
  std::vector<CanEvent> events_;  // ring, capacity fixed at open()
  int ev_head_ = 0, ev_count_ = 0;
  Stats stats_;

  void count_tx_failure(int e, std::uint64_t frames) noexcept;
  void push_event(const CanEvent& ev) noexcept;
};

/// One line naming `iface` and what to do, for an OpenError (used by open_result()).
std::string open_error_message(OpenError e, const std::string& iface, int sys_errno);

}  // namespace wavecue::can
