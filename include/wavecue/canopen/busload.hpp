#pragma once
// Worst-case CAN bus time, counted exactly as Linux's include/linux/can/length.h counts it
// (can_frame_bits(), kernel 6.5+), for 11-bit identifiers:
//
//   classical, n data bytes:  stuffed(19 + 8n + 16) + 9 + 3
//       19 = SOF, ID, RTR, IDE, FDF/r0, DLC;  16 = CRC15 + CRC delimiter;  9 = ACK slot,
//       ACK delimiter, EOF;  3 = intermission.  Worst-case stuffing stuffed(L) = L + (L-1)/4
//       (integer division: one stuff bit every 4 bits after the first, alternating runs).
//       => 55 + 10n bits (n = 8: 135; unstuffed 47 + 8n = 111). Brief's "47 + 8n +
//       floor((34+8n-1)/4)" is the same number: its 47 already holds the 3 intermission bits.
//   CAN FD, n data bytes:     stuffed(22 + 8n) + (n <= 16 ? 28 : 33) + 9 + 3
//       22 = SOF, ID, RRS, IDE, FDF, res, BRS, ESI, DLC;  28/33 = stuff count + CRC17/CRC21 +
//       CRC delimiter + fixed stuff bits (never dynamically stuffed).
//
// The kernel counts bits, not time. With bit-rate switch (BRS) the data phase runs at the
// data bit rate. Our split (ISO 11898-1: the switch is at the BRS sample point and back at the
// CRC delimiter sample point; we count BRS and CRC delimiter whole on the nominal/data side):
//   nominal (arbitration) phase: SOF, ID, RRS, IDE, FDF, res, BRS = 17 bits, their worst-case
//     stuffing (17-1)/4 = 4 bits, and ACK, ACK delimiter, EOF, intermission = 12 bits;
//   data phase: ESI + DLC (5), 8n data bits, the rest of the dynamic stuff bits, the CRC field.
// The two parts add up to the kernel's can_frame_bits() exactly (tested).
//
// canbusload (can-utils 2020.11, Debian 12) counts classical frames as 55 + 10n bits worst
// case (-i: 47 + 8n) — identical to the kernel for 11-bit ids — and does not count CAN FD
// frames at all (its socket does not enable CAN_RAW_FD_FRAMES). docs/canopen.md has the
// comparison.

#include <cstdint>

namespace wavecue::canopen {

struct FrameBits {
  std::uint32_t nominal = 0;  // bits at the nominal (arbitration) bit rate
  std::uint32_t data = 0;     // bits at the data bit rate (FD with BRS only; else 0)
  std::uint32_t total() const noexcept { return nominal + data; }
};

/// Kernel can_frame_bits(is_fd, is_eff = false, bitstuffing, intermission = true, len).
constexpr std::uint32_t kernel_frame_bits(bool fd, bool worst_stuffing, std::uint32_t len) {
  auto stuffed = [&](std::uint32_t l) { return worst_stuffing ? l + (l - 1) / 4 : l; };
  if (!fd) return stuffed(19 + 8 * len + 16) + 9 + 3;
  return stuffed(22 + 8 * len) + (len <= 16 ? 28u : 33u) + 9 + 3;
}

/// The same bits split by phase. `brs` only matters for FD.
constexpr FrameBits frame_bits(bool fd, bool brs, bool worst_stuffing, std::uint32_t len) {
  const std::uint32_t total = kernel_frame_bits(fd, worst_stuffing, len);
  if (!fd || !brs) return {total, 0};
  const std::uint32_t arb_stuff = worst_stuffing ? (17 - 1) / 4 : 0;
  const std::uint32_t nominal = 17 + arb_stuff + 12;
  return {nominal, total - nominal};
}

/// Seconds on the wire for one frame.
constexpr double frame_time_s(const FrameBits& b, double nominal_bps, double data_bps) {
  return static_cast<double>(b.nominal) / nominal_bps +
         (b.data > 0 ? static_cast<double>(b.data) / data_bps : 0.0);
}

/// canbusload's own count (can-utils 2020.11 canframelen.c, classical 11-bit frames only).
constexpr std::uint32_t canbusload_bits(bool worst_stuffing, std::uint32_t len) {
  return worst_stuffing ? 55 + 10 * len : 47 + 8 * len;
}

}  // namespace wavecue::canopen
