#pragma once
// CAN frames and CAN error events as the rest of wavecue sees them: plain, fixed-size,
// trivially copyable data, independent of <linux/can.h> (src/can/socket.cpp converts to and
// from struct can_frame / struct canfd_frame and static_asserts the constants below against
// the kernel's).
//
// Frame: one classical (<= 8 data bytes) or CAN FD (<= 64 data bytes) data frame, or a classical
// remote frame (rtr). `id` holds the bare 11- or 29-bit identifier; the kernel's flag bits
// (CAN_EFF_FLAG, CAN_RTR_FLAG, CAN_ERR_FLAG) live in the bool fields instead.
//
// CanEvent: one CAN error frame (linux/can/error.h) received from the kernel, decoded. The
// CAN driver produces these on a real controller (bus-off, error-passive, restarted, ...);
// on vcan nothing produces them unless a test injects one (CanSocket::inject_error_frame).

#include <array>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "wavecue/core/conventions.hpp"

namespace wavecue::can {

inline constexpr std::uint8_t kMaxClassicalLen = 8;   // CAN_MAX_DLEN
inline constexpr std::uint8_t kMaxFdLen = 64;         // CANFD_MAX_DLEN
inline constexpr std::uint32_t kMaxStandardId = 0x7FF;       // CAN_SFF_MASK
inline constexpr std::uint32_t kMaxExtendedId = 0x1FFFFFFF;  // CAN_EFF_MASK

/// True if `len` is a length a CAN FD frame can carry (0..8, 12, 16, 20, 24, 32, 48, 64).
constexpr bool is_valid_fd_len(std::uint8_t len) {
  return len <= 8 || len == 12 || len == 16 || len == 20 || len == 24 || len == 32 ||
         len == 48 || len == 64;
}

struct Frame {
  std::uint32_t id = 0;       // 11-bit (extended=false) or 29-bit (extended=true) identifier
  bool extended = false;      // 29-bit identifier (CAN_EFF_FLAG)
  bool rtr = false;           // classical remote frame (CAN_RTR_FLAG); not allowed with fd
  bool fd = false;            // CAN FD frame (sent/received as struct canfd_frame)
  bool brs = false;           // FD only: bit-rate switch in the data phase (CANFD_BRS)
  bool esi = false;           // FD only, receive: transmitter was error-passive (CANFD_ESI)
  std::uint8_t len = 0;       // data bytes: 0..8 classical, is_valid_fd_len() for fd
  std::array<std::uint8_t, kMaxFdLen> data{};  // payload; bytes >= len are unspecified
  time_ns rx_time = 0;        // receive: kernel timestamp (see CanSocket::Options::clock); 0 = none

  /// True if the frame can be sent as it is (id in range, len fits the kind, no rtr+fd).
  constexpr bool valid() const {
    if (id > (extended ? kMaxExtendedId : kMaxStandardId)) return false;
    if (fd) return !rtr && is_valid_fd_len(len);
    return !brs && !esi && len <= kMaxClassicalLen;
  }
};

static_assert(std::is_trivially_copyable_v<Frame>);

/// Error classes: the bits of can_id & CAN_ERR_MASK of a Linux CAN error frame.
namespace err {
inline constexpr std::uint32_t kTxTimeout = 0x001;   // CAN_ERR_TX_TIMEOUT
inline constexpr std::uint32_t kLostArb = 0x002;     // CAN_ERR_LOSTARB     data[0] = bit
inline constexpr std::uint32_t kController = 0x004;  // CAN_ERR_CRTL        data[1] = state
inline constexpr std::uint32_t kProtocol = 0x008;    // CAN_ERR_PROT        data[2], data[3]
inline constexpr std::uint32_t kTransceiver = 0x010; // CAN_ERR_TRX         data[4]
inline constexpr std::uint32_t kNoAck = 0x020;       // CAN_ERR_ACK
inline constexpr std::uint32_t kBusOff = 0x040;      // CAN_ERR_BUSOFF
inline constexpr std::uint32_t kBusError = 0x080;    // CAN_ERR_BUSERROR
inline constexpr std::uint32_t kRestarted = 0x100;   // CAN_ERR_RESTARTED
inline constexpr std::uint32_t kCounters = 0x200;    // CAN_ERR_CNT         data[6] tx, data[7] rx
inline constexpr std::uint32_t kAll = 0x1FFFFFFF;    // CAN_ERR_MASK

// data[1] bits when kController is set (CAN_ERR_CRTL_*).
inline constexpr std::uint8_t kCtrlRxOverflow = 0x01;
inline constexpr std::uint8_t kCtrlTxOverflow = 0x02;
inline constexpr std::uint8_t kCtrlRxWarning = 0x04;
inline constexpr std::uint8_t kCtrlTxWarning = 0x08;
inline constexpr std::uint8_t kCtrlRxPassive = 0x10;
inline constexpr std::uint8_t kCtrlTxPassive = 0x20;
inline constexpr std::uint8_t kCtrlActive = 0x40;   // back to error-active
}  // namespace err

/// Controller state as the error frames report it (linux/can/netlink.h CAN_STATE_* order).
enum class ControllerState : std::uint8_t { active, warning, passive, bus_off };

/// One received CAN error frame, decoded. Fields are as the kernel sent them; the helpers
/// answer the questions the CANopen master and the safety layer ask.
struct CanEvent {
  time_ns time = 0;                     // kernel receive timestamp (same clock as Frame::rx_time)
  std::uint32_t error_class = 0;        // err::k* bits (can_id & CAN_ERR_MASK)
  std::array<std::uint8_t, 8> data{};   // raw error-frame payload (linux/can/error.h)

  constexpr bool bus_off() const { return (error_class & err::kBusOff) != 0; }
  constexpr bool restarted() const { return (error_class & err::kRestarted) != 0; }
  constexpr bool controller(std::uint8_t bits) const {
    return (error_class & err::kController) != 0 && (data[1] & bits) != 0;
  }
  constexpr bool error_passive() const {
    return controller(err::kCtrlRxPassive | err::kCtrlTxPassive);
  }
  constexpr bool error_warning() const {
    return controller(err::kCtrlRxWarning | err::kCtrlTxWarning);
  }
  constexpr bool back_to_active() const { return controller(err::kCtrlActive); }
  constexpr bool rx_overflow() const { return controller(err::kCtrlRxOverflow); }
  constexpr bool tx_overflow() const { return controller(err::kCtrlTxOverflow); }
  constexpr bool no_ack() const { return (error_class & err::kNoAck) != 0; }
  constexpr bool lost_arbitration() const { return (error_class & err::kLostArb) != 0; }
  constexpr bool protocol_error() const { return (error_class & err::kProtocol) != 0; }
  constexpr bool bus_error() const { return (error_class & err::kBusError) != 0; }
  constexpr bool has_counters() const { return (error_class & err::kCounters) != 0; }
  constexpr std::uint8_t tx_error_count() const { return data[6]; }
  constexpr std::uint8_t rx_error_count() const { return data[7]; }

  /// The worst state this event reports (bus_off > passive > warning > active).
  constexpr ControllerState state() const {
    if (bus_off()) return ControllerState::bus_off;
    if (error_passive()) return ControllerState::passive;
    if (error_warning()) return ControllerState::warning;
    return ControllerState::active;
  }
};

static_assert(std::is_trivially_copyable_v<CanEvent>);

/// Writes a short text for an event ("bus-off", "error-passive tx", ...) into buf, NUL
/// terminated; returns the length written (truncated to n-1). No allocation.
std::size_t describe(const CanEvent& e, char* buf, std::size_t n) noexcept;

/// Writes a frame in candump -L / cansend syntax ("123#DEADBEEF", "12345678#R",
/// "123##1112233"); returns the length written (truncated to n-1). No allocation.
std::size_t format_frame(const Frame& f, char* buf, std::size_t n) noexcept;

/// Parses cansend syntax (the inverse of format_frame). Returns false on malformed text.
bool parse_frame(const char* text, Frame& out) noexcept;

}  // namespace wavecue::can
