// SocketCAN CAN_RAW transport. See include/wavecue/can/socket.hpp and docs/can_transport.md.
#include "wavecue/can/socket.hpp"

#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <net/if_arp.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace wavecue::can {

// The header's constants must be the kernel's.
static_assert(kMaxClassicalLen == CAN_MAX_DLEN);
static_assert(kMaxFdLen == CANFD_MAX_DLEN);
static_assert(kMaxStandardId == CAN_SFF_MASK);
static_assert(kMaxExtendedId == CAN_EFF_MASK);
static_assert(err::kTxTimeout == CAN_ERR_TX_TIMEOUT && err::kLostArb == CAN_ERR_LOSTARB &&
              err::kController == CAN_ERR_CRTL && err::kProtocol == CAN_ERR_PROT &&
              err::kTransceiver == CAN_ERR_TRX && err::kNoAck == CAN_ERR_ACK &&
              err::kBusOff == CAN_ERR_BUSOFF && err::kBusError == CAN_ERR_BUSERROR &&
              err::kRestarted == CAN_ERR_RESTARTED && err::kAll == CAN_ERR_MASK);
static_assert(err::kCtrlRxOverflow == CAN_ERR_CRTL_RX_OVERFLOW &&
              err::kCtrlTxOverflow == CAN_ERR_CRTL_TX_OVERFLOW &&
              err::kCtrlRxWarning == CAN_ERR_CRTL_RX_WARNING &&
              err::kCtrlTxWarning == CAN_ERR_CRTL_TX_WARNING &&
              err::kCtrlRxPassive == CAN_ERR_CRTL_RX_PASSIVE &&
              err::kCtrlTxPassive == CAN_ERR_CRTL_TX_PASSIVE &&
              err::kCtrlActive == CAN_ERR_CRTL_ACTIVE);
#ifdef CAN_ERR_CNT
static_assert(err::kCounters == CAN_ERR_CNT);
#endif

namespace {

constexpr int kMaxBatchLimit = 1024;
// Control buffer per received message: SCM_TIMESTAMPNS (timespec) + SO_RXQ_OVFL (u32).
constexpr std::size_t kCmsgBytes = CMSG_SPACE(sizeof(struct timespec)) + CMSG_SPACE(sizeof(std::uint32_t));

time_ns now_ns(clockid_t c) noexcept {
  struct timespec ts {};
  clock_gettime(c, &ts);
  return static_cast<time_ns>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
}

}  // namespace

// All per-frame memory: fixed arrays sized once in open().
struct CanSocket::Buffers {
  std::vector<canfd_frame> tx, rx;
  std::vector<iovec> tx_iov, rx_iov;
  std::vector<mmsghdr> tx_msg, rx_msg;
  std::vector<unsigned char> cmsg;  // kCmsgBytes per rx message, aligned as cmsghdr
};

std::string open_error_message(OpenError e, const std::string& iface, int sys_errno) {
  const std::string q = "'" + iface + "'";
  const std::string err = sys_errno != 0 ? std::string(" (") + std::strerror(sys_errno) + ")" : "";
  switch (e) {
    case OpenError::none:
      return "";
    case OpenError::no_can_support:
      return "cannot open CAN interface " + q + ": this kernel has no SocketCAN" + err +
             "; load it (modprobe can can-raw) or run inside the vcan bench (hil/bench/run-in-bench.sh)";
    case OpenError::no_such_interface:
      return "CAN interface " + q + " does not exist" + err +
             "; check the name (ip link show) or create a virtual one (ip link add dev " + iface +
             " type vcan && ip link set " + iface + " up)";
    case OpenError::not_can:
      return "interface " + q + " is not a CAN interface; give a CAN device such as can0 or vcan0 (ip -details link show " + iface + ")";
    case OpenError::permission_denied:
      return "permission denied opening CAN interface " + q + err +
             "; CAN_RAW needs no privilege, so a sandbox is refusing AF_CAN sockets: lift it (seccomp/container profile, systemd RestrictAddressFamilies=, SELinux/AppArmor policy) or run outside it";
    case OpenError::fd_not_supported:
      return "CAN interface " + q + " is not CAN FD capable (MTU 16) but CAN FD is required; enable it (ip link set " + iface +
             " mtu 72, or for a real controller: ip link set " + iface + " type can bitrate 1000000 dbitrate 5000000 fd on)";
    case OpenError::interface_down:
      return "CAN interface " + q + " is down; bring it up (ip link set " + iface + " up)";
    case OpenError::bad_options:
      return "bad CAN socket options for " + q + err;
    case OpenError::system:
      return "cannot open CAN interface " + q + err;
  }
  return "cannot open CAN interface " + q;
}

namespace {
OpenResult fail(OpenError e, const std::string& iface, int sys_errno, int fd,
                const std::string& extra = "") {
  if (fd >= 0) close(fd);
  OpenResult r;
  r.error = e;
  r.sys_errno = sys_errno;
  r.message = open_error_message(e, iface, sys_errno) + extra;
  return r;
}
bool errno_is_permission(int e) { return e == EPERM || e == EACCES; }
}  // namespace

OpenResult CanSocket::open_result(const std::string& iface, const Options& opt) {
  if (iface.empty() || iface.size() >= IFNAMSIZ) {
    return fail(OpenError::no_such_interface, iface, 0, -1,
                iface.empty() ? " (empty name)" : " (name longer than 15 characters)");
  }
  if (opt.max_batch < 1 || opt.max_batch > kMaxBatchLimit || opt.event_capacity < 1 ||
      opt.event_capacity > 65536 || opt.sndbuf_bytes < 0 || opt.rcvbuf_bytes < 0) {
    return fail(OpenError::bad_options, iface, 0, -1,
                ": max_batch must be 1..1024, event_capacity 1..65536, buffer sizes >= 0");
  }
  for (const Filter& f : opt.filters) {
    if (f.id > (f.extended ? kMaxExtendedId : kMaxStandardId)) {
      return fail(OpenError::bad_options, iface, 0, -1, ": filter id out of range");
    }
  }

  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    const int e = errno;
    if (errno_is_permission(e)) return fail(OpenError::permission_denied, iface, e, -1);
    if (e == EAFNOSUPPORT || e == EPROTONOSUPPORT || e == ESOCKTNOSUPPORT)
      return fail(OpenError::no_can_support, iface, e, -1);
    return fail(OpenError::system, iface, e, -1, ": socket(PF_CAN, SOCK_RAW, CAN_RAW) failed");
  }

  struct ifreq ifr {};
  std::memcpy(ifr.ifr_name, iface.c_str(), iface.size() + 1);
  if (ioctl(fd, SIOCGIFINDEX, &ifr) < 0) {
    const int e = errno;
    if (e == ENODEV) return fail(OpenError::no_such_interface, iface, 0, fd);
    if (errno_is_permission(e)) return fail(OpenError::permission_denied, iface, e, fd);
    return fail(OpenError::system, iface, e, fd, ": SIOCGIFINDEX failed");
  }
  const int ifindex = ifr.ifr_ifindex;

  if (ioctl(fd, SIOCGIFHWADDR, &ifr) < 0) {
    const int e = errno;
    return fail(OpenError::system, iface, e, fd, ": SIOCGIFHWADDR failed");
  }
  if (ifr.ifr_hwaddr.sa_family != ARPHRD_CAN) return fail(OpenError::not_can, iface, 0, fd);

  if (ioctl(fd, SIOCGIFMTU, &ifr) < 0) {
    const int e = errno;
    return fail(OpenError::system, iface, e, fd, ": SIOCGIFMTU failed");
  }
  const bool fd_capable = ifr.ifr_mtu == static_cast<int>(CANFD_MTU);
  if (opt.fd == FdMode::required && !fd_capable)
    return fail(OpenError::fd_not_supported, iface, 0, fd);
  const bool use_fd = fd_capable && opt.fd != FdMode::off;

  if (ioctl(fd, SIOCGIFFLAGS, &ifr) < 0) {
    const int e = errno;
    return fail(OpenError::system, iface, e, fd, ": SIOCGIFFLAGS failed");
  }
  if (opt.require_up && (ifr.ifr_flags & IFF_UP) == 0)
    return fail(OpenError::interface_down, iface, 0, fd);

  auto setopt = [&](int level, int name, const void* val, socklen_t len, const char* what)
      -> std::optional<OpenResult> {
    if (setsockopt(fd, level, name, val, len) == 0) return std::nullopt;
    const int e = errno;
    if (errno_is_permission(e)) return fail(OpenError::permission_denied, iface, e, fd);
    return fail(OpenError::system, iface, e, fd, std::string(": setsockopt ") + what + " failed");
  };

  // Receive filters.
  std::vector<can_filter> kf;
  if (opt.receive_data) {
    for (const Filter& f : opt.filters) {
      can_filter k{};
      k.can_id = f.id | (f.extended ? CAN_EFF_FLAG : 0u) | (f.invert ? CAN_INV_FILTER : 0u);
      k.can_mask = f.mask & (f.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
      if (f.match_kind) k.can_mask |= CAN_EFF_FLAG;
      kf.push_back(k);
    }
    if (!kf.empty()) {
      if (auto r = setopt(SOL_CAN_RAW, CAN_RAW_FILTER, kf.data(),
                          static_cast<socklen_t>(kf.size() * sizeof(can_filter)), "CAN_RAW_FILTER"))
        return std::move(*r);
    }
  } else {
    if (auto r = setopt(SOL_CAN_RAW, CAN_RAW_FILTER, nullptr, 0, "CAN_RAW_FILTER"))
      return std::move(*r);
  }
  const can_err_mask_t em = opt.error_mask & CAN_ERR_MASK;
  if (auto r = setopt(SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &em, sizeof em, "CAN_RAW_ERR_FILTER"))
    return std::move(*r);
  const int loop = opt.loopback ? 1 : 0;
  if (auto r = setopt(SOL_CAN_RAW, CAN_RAW_LOOPBACK, &loop, sizeof loop, "CAN_RAW_LOOPBACK"))
    return std::move(*r);
  const int own = opt.receive_own ? 1 : 0;
  if (auto r = setopt(SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &own, sizeof own, "CAN_RAW_RECV_OWN_MSGS"))
    return std::move(*r);
  if (use_fd) {
    const int on = 1;
    if (auto r = setopt(SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on, "CAN_RAW_FD_FRAMES"))
      return std::move(*r);
  }
  if (opt.clock != TimestampClock::none) {
    const int on = 1;
    if (auto r = setopt(SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on, "SO_TIMESTAMPNS"))
      return std::move(*r);
  }
  {
    const int on = 1;
    if (auto r = setopt(SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on, "SO_RXQ_OVFL"))
      return std::move(*r);
  }
  if (opt.sndbuf_bytes > 0) {
    if (auto r = setopt(SOL_SOCKET, SO_SNDBUF, &opt.sndbuf_bytes, sizeof opt.sndbuf_bytes, "SO_SNDBUF"))
      return std::move(*r);
  }
  if (opt.rcvbuf_bytes > 0) {
    if (auto r = setopt(SOL_SOCKET, SO_RCVBUF, &opt.rcvbuf_bytes, sizeof opt.rcvbuf_bytes, "SO_RCVBUF"))
      return std::move(*r);
  }

  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifindex;
  if (bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) < 0) {
    const int e = errno;
    if (e == ENODEV) return fail(OpenError::no_such_interface, iface, e, fd);
    if (errno_is_permission(e)) return fail(OpenError::permission_denied, iface, e, fd);
    return fail(OpenError::system, iface, e, fd, ": bind failed");
  }

  std::unique_ptr<CanSocket> s(new CanSocket());
  s->fd_ = fd;
  s->ifindex_ = ifindex;
  s->iface_ = iface;
  s->fd_enabled_ = use_fd;
  s->max_batch_ = opt.max_batch;
  s->clock_ = opt.clock;
  s->events_.resize(static_cast<std::size_t>(opt.event_capacity));
  auto b = std::make_unique<Buffers>();
  const auto n = static_cast<std::size_t>(opt.max_batch);
  b->tx.resize(n);
  b->rx.resize(n);
  b->tx_iov.resize(n);
  b->rx_iov.resize(n);
  b->tx_msg.resize(n);
  b->rx_msg.resize(n);
  b->cmsg.resize(n * kCmsgBytes + alignof(cmsghdr));
  for (std::size_t i = 0; i < n; ++i) {
    b->tx_iov[i] = iovec{&b->tx[i], CAN_MTU};
    b->rx_iov[i] = iovec{&b->rx[i], sizeof(canfd_frame)};
    b->tx_msg[i] = mmsghdr{};
    b->tx_msg[i].msg_hdr.msg_iov = &b->tx_iov[i];
    b->tx_msg[i].msg_hdr.msg_iovlen = 1;
    b->rx_msg[i] = mmsghdr{};
    b->rx_msg[i].msg_hdr.msg_iov = &b->rx_iov[i];
    b->rx_msg[i].msg_hdr.msg_iovlen = 1;
  }
  s->buf_ = std::move(b);
  s->resync_clock();
  OpenResult r;
  r.socket = std::move(s);
  return r;
}

std::unique_ptr<CanSocket> CanSocket::open(const std::string& iface, const Options& opt) {
  OpenResult r = open_result(iface, opt);
  if (!r) throw CanOpenError(r.error, r.message);
  return std::move(r.socket);
}

CanSocket::~CanSocket() {
  if (fd_ >= 0) close(fd_);
}

void CanSocket::resync_clock() noexcept {
  if (clock_ != TimestampClock::monotonic) {
    real_minus_mono_ = 0;
    offset_uncertainty_ = 0;
    return;
  }
  // Bracket a realtime read by two monotonic reads and take the midpoint; keep the narrowest
  // of a few tries (a preemption between the reads widens the bracket, not the estimate).
  time_ns best_width = -1;
  for (int i = 0; i < 5; ++i) {
    const time_ns m0 = now_ns(CLOCK_MONOTONIC);
    const time_ns r = now_ns(CLOCK_REALTIME);
    const time_ns m1 = now_ns(CLOCK_MONOTONIC);
    if (best_width < 0 || m1 - m0 < best_width) {
      best_width = m1 - m0;
      real_minus_mono_ = r - (m0 + (m1 - m0) / 2);
    }
  }
  offset_uncertainty_ = best_width / 2 + 1;
}

void CanSocket::count_tx_failure(int e, std::uint64_t frames) noexcept {
  stats_.last_tx_errno = e;
  switch (e) {
    case ENOBUFS:
      stats_.tx_enobufs += frames;
      break;
    case EAGAIN:
#if EWOULDBLOCK != EAGAIN
    case EWOULDBLOCK:
#endif
      stats_.tx_eagain += frames;
      break;
    case ENETDOWN:
    case ENXIO:
    case ENODEV:
      stats_.tx_netdown += frames;
      break;
    case EINVAL:
    case EMSGSIZE:
      stats_.tx_invalid += frames;
      break;
    default:
      stats_.tx_other += frames;
      break;
  }
}

int CanSocket::send(const Frame* frames, int n) noexcept {
  if (n <= 0 || frames == nullptr) return 0;
  Buffers& b = *buf_;
  int take = n;
  if (take > max_batch_) {
    // Frames beyond the batch size are refused as a whole (the caller sized the batch).
    stats_.tx_invalid += static_cast<std::uint64_t>(n - max_batch_);
    stats_.last_tx_errno = EMSGSIZE;
    take = max_batch_;
  }
  // Convert the valid prefix.
  int k = 0;
  for (; k < take; ++k) {
    const Frame& f = frames[k];
    if (!f.valid() || (f.fd && !fd_enabled_)) break;
    canfd_frame& c = b.tx[static_cast<std::size_t>(k)];
    c.can_id = f.id | (f.extended ? CAN_EFF_FLAG : 0u) | (f.rtr ? CAN_RTR_FLAG : 0u);
    c.len = f.len;
    c.flags = 0;
    c.__res0 = 0;
    c.__res1 = 0;
    if (f.fd) {
      c.flags = static_cast<__u8>((f.brs ? CANFD_BRS : 0) |
#ifdef CANFD_FDF
                                  CANFD_FDF |
#endif
                                  0);
      std::memcpy(c.data, f.data.data(), f.len);
      b.tx_iov[static_cast<std::size_t>(k)].iov_len = CANFD_MTU;
    } else {
      std::memcpy(c.data, f.data.data(), f.rtr ? 0 : f.len);
      b.tx_iov[static_cast<std::size_t>(k)].iov_len = CAN_MTU;
    }
  }
  if (k < take) {
    stats_.tx_invalid += 1;
    stats_.tx_aborted += static_cast<std::uint64_t>(take - k - 1);
    stats_.last_tx_errno = EINVAL;
  }
  // Send the prefix [0, k). sendmmsg stops at the first failing message and, if some were
  // sent, returns their count and drops the errno: retry the remainder to learn the cause.
  // Bounded: each round either sends >= 1 frame or ends the loop.
  int sent = 0;
  while (sent < k) {
    ++stats_.tx_calls;
    const int r = sendmmsg(fd_, &b.tx_msg[static_cast<std::size_t>(sent)],
                           static_cast<unsigned>(k - sent), MSG_DONTWAIT);
    if (r < 0) {
      if (errno == EINTR) continue;
      count_tx_failure(errno, static_cast<std::uint64_t>(k - sent));
      break;
    }
    if (r == 0) {  // not expected from the kernel; count rather than spin
      count_tx_failure(EIO, static_cast<std::uint64_t>(k - sent));
      break;
    }
    sent += r;
  }
  stats_.tx_frames += static_cast<std::uint64_t>(sent);
  return sent;
}

int CanSocket::inject_error_frame(std::uint32_t error_class,
                                  const std::array<std::uint8_t, 8>& data) noexcept {
  can_frame c{};
  c.can_id = CAN_ERR_FLAG | (error_class & CAN_ERR_MASK);
  c.len = CAN_ERR_DLC;
  std::memcpy(c.data, data.data(), 8);
  ++stats_.tx_calls;
  const ssize_t r = ::send(fd_, &c, CAN_MTU, MSG_DONTWAIT);
  if (r != static_cast<ssize_t>(CAN_MTU)) {
    count_tx_failure(r < 0 ? errno : EIO, 1);
    return 0;
  }
  ++stats_.tx_frames;
  return 1;
}

void CanSocket::push_event(const CanEvent& ev) noexcept {
  const int cap = static_cast<int>(events_.size());
  if (ev_count_ == cap) {
    ++stats_.events_lost;
    return;
  }
  events_[static_cast<std::size_t>((ev_head_ + ev_count_) % cap)] = ev;
  ++ev_count_;
}

int CanSocket::take_events(CanEvent* out, int max) noexcept {
  const int cap = static_cast<int>(events_.size());
  int k = 0;
  while (k < max && ev_count_ > 0) {
    out[k++] = events_[static_cast<std::size_t>(ev_head_)];
    ev_head_ = (ev_head_ + 1) % cap;
    --ev_count_;
  }
  return k;
}

int CanSocket::pending_events() const noexcept { return ev_count_; }

int CanSocket::receive(Frame* out, int max) noexcept {
  if (max <= 0 || out == nullptr) return 0;
  Buffers& b = *buf_;
  const int want = std::min(max, max_batch_);
  auto* cbase = b.cmsg.data();
  const auto mis = reinterpret_cast<std::uintptr_t>(cbase) % alignof(cmsghdr);
  if (mis != 0) cbase += alignof(cmsghdr) - mis;
  for (int i = 0; i < want; ++i) {
    msghdr& h = b.rx_msg[static_cast<std::size_t>(i)].msg_hdr;
    h.msg_control = cbase + static_cast<std::size_t>(i) * kCmsgBytes;
    h.msg_controllen = kCmsgBytes;
    h.msg_flags = 0;
    b.rx_msg[static_cast<std::size_t>(i)].msg_len = 0;
  }
  ++stats_.rx_calls;
  int r;
  do {
    r = recvmmsg(fd_, b.rx_msg.data(), static_cast<unsigned>(want), MSG_DONTWAIT, nullptr);
  } while (r < 0 && errno == EINTR);
  if (r < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK) return 0;
    ++stats_.rx_errors;
    stats_.last_rx_errno = errno;
    return -1;
  }
  int k = 0;
  for (int i = 0; i < r; ++i) {
    const mmsghdr& m = b.rx_msg[static_cast<std::size_t>(i)];
    const canfd_frame& c = b.rx[static_cast<std::size_t>(i)];
    time_ns ts = 0;
    for (cmsghdr* cm = CMSG_FIRSTHDR(&m.msg_hdr); cm != nullptr;
         cm = CMSG_NXTHDR(const_cast<msghdr*>(&m.msg_hdr), cm)) {
      if (cm->cmsg_level != SOL_SOCKET) continue;
      if (cm->cmsg_type == SCM_TIMESTAMPNS) {
        struct timespec t {};
        std::memcpy(&t, CMSG_DATA(cm), sizeof t);
        ts = static_cast<time_ns>(t.tv_sec) * kNsPerS + t.tv_nsec - real_minus_mono_;
      } else if (cm->cmsg_type == SO_RXQ_OVFL) {
        std::uint32_t drops = 0;
        std::memcpy(&drops, CMSG_DATA(cm), sizeof drops);
        stats_.rx_kernel_drops = drops;  // the kernel's cumulative count for this socket
      }
    }
    if (clock_ == TimestampClock::none) ts = 0;
    const bool classical = m.msg_len == CAN_MTU;
    const bool fdf = m.msg_len == CANFD_MTU;
    if ((!classical && !fdf) || (m.msg_hdr.msg_flags & MSG_TRUNC) != 0) {
      ++stats_.rx_malformed;
      continue;
    }
    if ((c.can_id & CAN_ERR_FLAG) != 0) {
      ++stats_.rx_error_frames;
      CanEvent ev;
      ev.time = ts;
      ev.error_class = c.can_id & CAN_ERR_MASK;
      std::memcpy(ev.data.data(), c.data, 8);
      push_event(ev);
      continue;
    }
    Frame& f = out[k++];
    f.extended = (c.can_id & CAN_EFF_FLAG) != 0;
    f.id = c.can_id & (f.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
    f.rtr = classical && (c.can_id & CAN_RTR_FLAG) != 0;
    f.fd = fdf;
    f.brs = fdf && (c.flags & CANFD_BRS) != 0;
    f.esi = fdf && (c.flags & CANFD_ESI) != 0;
    const std::uint8_t maxlen = fdf ? kMaxFdLen : kMaxClassicalLen;
    f.len = std::min<std::uint8_t>(c.len, maxlen);
    std::memcpy(f.data.data(), c.data, f.len);
    f.rx_time = ts;
  }
  stats_.rx_frames += static_cast<std::uint64_t>(k);
  return k;
}

int CanSocket::receive_wait(Frame* out, int max, time_ns timeout) noexcept {
  if (timeout != 0) {
    pollfd p{fd_, POLLIN, 0};
    struct timespec ts {};
    ts.tv_sec = static_cast<time_t>(timeout / kNsPerS);
    ts.tv_nsec = static_cast<long>(timeout % kNsPerS);
    int r;
    do {
      r = ppoll(&p, 1, timeout > 0 ? &ts : nullptr, nullptr);
    } while (r < 0 && errno == EINTR);
    if (r < 0) {
      ++stats_.rx_errors;
      stats_.last_rx_errno = errno;
      return -1;
    }
    if (r == 0) return 0;
  }
  return receive(out, max);
}

}  // namespace wavecue::can
