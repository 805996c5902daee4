#pragma once
// Frames for the CANopen layer: the transport's wavecue::can::Frame (plain data, no socket),
// little-endian field access and a fixed-capacity frame list. Codecs never touch a socket.

#include <array>
#include <cstdint>
#include <cstring>

#include "wavecue/can/frame.hpp"

namespace wavecue::canopen {

/// The CANopen layer uses the transport's frame type directly (no conversion in the cycle).
/// CANopen uses 11-bit identifiers and data frames only: codecs refuse extended or remote
/// frames.
using Frame = can::Frame;

/// True if `f` is a plain 11-bit data frame (what CANopen's predefined set uses).
inline bool is_canopen_frame(const Frame& f) noexcept {
  return !f.extended && !f.rtr && f.id <= 0x7FF;
}

/// The FD length a payload of `n` bytes is padded to (the DLC steps of ISO 11898-1).
constexpr std::uint8_t fd_padded_len(std::size_t n) noexcept {
  constexpr std::uint8_t steps[] = {8, 12, 16, 20, 24, 32, 48, 64};
  if (n <= 8) return static_cast<std::uint8_t>(n);
  for (std::uint8_t s : steps)
    if (n <= s) return s;
  return 64;
}

// Little-endian field access (CANopen is little-endian on the wire, CiA 301 §7.1.4).
inline void put_u16(std::uint8_t* p, std::uint16_t v) noexcept {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
inline void put_u32(std::uint8_t* p, std::uint32_t v) noexcept {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
inline void put_i32(std::uint8_t* p, std::int32_t v) noexcept {
  put_u32(p, static_cast<std::uint32_t>(v));
}
inline std::uint16_t get_u16(const std::uint8_t* p) noexcept {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
inline std::uint32_t get_u32(const std::uint8_t* p) noexcept {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
inline std::int32_t get_i32(const std::uint8_t* p) noexcept {
  return static_cast<std::int32_t>(get_u32(p));
}

/// A fixed-capacity list of frames for one bus (no allocation).
template <std::size_t N>
struct FrameList {
  std::array<Frame, N> frames{};
  std::size_t count = 0;
  /// Returns nullptr when full (the caller counts the overflow).
  Frame* push() noexcept { return count < N ? &frames[count++] : nullptr; }
  void clear() noexcept { count = 0; }
};

}  // namespace wavecue::canopen
