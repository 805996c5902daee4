// CiA 301 / 402 framing. See include/wavecue/canopen/protocol.hpp for the tables.
#include "wavecue/canopen/protocol.hpp"

namespace wavecue::canopen {

CobInfo classify(std::uint32_t id) noexcept {
  if (id > 0x7FF) return {};
  if (id == kCobNmt) return {CobKind::kNmt, 0};
  if (id == kCobSync) return {CobKind::kSync, 0};
  const std::uint32_t fn = id & 0x780;
  const auto node = static_cast<std::uint8_t>(id & 0x7F);
  if (node == 0) return {};
  switch (fn) {
    case 0x080: return {CobKind::kEmcy, node};
    case 0x180: return {CobKind::kTpdo1, node};
    case 0x280: return {CobKind::kTpdo2, node};
    case 0x380: return {CobKind::kTpdo3, node};
    case 0x480: return {CobKind::kTpdo4, node};
    case 0x200: return {CobKind::kRpdo1, node};
    case 0x300: return {CobKind::kRpdo2, node};
    case 0x400: return {CobKind::kRpdo3, node};
    case 0x500: return {CobKind::kRpdo4, node};
    case 0x580: return {CobKind::kSdoTx, node};
    case 0x600: return {CobKind::kSdoRx, node};
    case 0x700: return {CobKind::kHeartbeat, node};
    default: return {};
  }
}

Frame make_nmt(NmtCommand cs, std::uint8_t node) noexcept {
  Frame f;
  f.id = kCobNmt;
  f.len = 2;
  f.data[0] = static_cast<std::uint8_t>(cs);
  f.data[1] = node;
  return f;
}

std::optional<NmtRequest> parse_nmt(const Frame& f) noexcept {
  if (!is_canopen_frame(f) || f.id != kCobNmt || f.len != 2) return std::nullopt;
  const std::uint8_t cs = f.data[0];
  if (cs != 0x01 && cs != 0x02 && cs != 0x80 && cs != 0x81 && cs != 0x82) return std::nullopt;
  if (f.data[1] > 127) return std::nullopt;
  return NmtRequest{static_cast<NmtCommand>(cs), f.data[1]};
}

Frame make_heartbeat(std::uint8_t node, NmtState s) noexcept {
  Frame f;
  f.id = kCobHeartbeat + node;
  f.len = 1;
  f.data[0] = static_cast<std::uint8_t>(s);
  return f;
}

std::optional<NmtState> parse_heartbeat(const Frame& f) noexcept {
  if (!is_canopen_frame(f) || classify(f.id).kind != CobKind::kHeartbeat || f.len != 1)
    return std::nullopt;
  // Bit 7 is the toggle bit of node guarding; heartbeat sends it as 0.
  const std::uint8_t s = f.data[0];
  if (s != 0x00 && s != 0x04 && s != 0x05 && s != 0x7F) return std::nullopt;
  return static_cast<NmtState>(s);
}

Frame make_sync() noexcept {
  Frame f;
  f.id = kCobSync;
  f.len = 0;
  return f;
}

Frame make_emcy(const Emcy& e) noexcept {
  Frame f;
  f.id = kCobEmcy + e.node;
  f.len = 8;
  put_u16(&f.data[0], e.code);
  f.data[2] = e.error_register;
  for (std::size_t i = 0; i < 5; ++i) f.data[3 + i] = e.vendor[i];
  return f;
}

std::optional<Emcy> parse_emcy(const Frame& f) noexcept {
  const CobInfo c = classify(f.id);
  if (!is_canopen_frame(f) || c.kind != CobKind::kEmcy || f.len != 8) return std::nullopt;
  Emcy e;
  e.node = c.node;
  e.code = get_u16(&f.data[0]);
  e.error_register = f.data[2];
  for (std::size_t i = 0; i < 5; ++i) e.vendor[i] = f.data[3 + i];
  return e;
}

Frame make_sdo(std::uint8_t node, const Sdo& s) noexcept {
  Frame f;
  f.len = 8;
  const bool to_server = s.type == SdoType::kDownloadRequest || s.type == SdoType::kUploadRequest;
  f.id = (to_server ? kCobSdoRx : kCobSdoTx) + node;
  const std::uint8_t n = s.size >= 1 && s.size <= 4 ? s.size : 4;
  switch (s.type) {
    case SdoType::kDownloadRequest:
      f.data[0] = static_cast<std::uint8_t>(0x23 | ((4 - n) << 2));
      break;
    case SdoType::kDownloadResponse: f.data[0] = 0x60; break;
    case SdoType::kUploadRequest: f.data[0] = 0x40; break;
    case SdoType::kUploadResponse:
      f.data[0] = static_cast<std::uint8_t>(0x43 | ((4 - n) << 2));
      break;
    case SdoType::kAbort: f.data[0] = 0x80; break;
  }
  put_u16(&f.data[1], s.index);
  f.data[3] = s.sub;
  const bool carries_data = s.type == SdoType::kDownloadRequest ||
                            s.type == SdoType::kUploadResponse || s.type == SdoType::kAbort;
  if (carries_data) {
    const std::uint8_t bytes = s.type == SdoType::kAbort ? 4 : n;
    for (std::uint8_t i = 0; i < bytes; ++i)
      f.data[4 + i] = static_cast<std::uint8_t>(s.value >> (8 * i));
  }
  return f;
}

std::optional<Sdo> parse_sdo(const Frame& f, bool from_server) noexcept {
  const CobInfo c = classify(f.id);
  if (!is_canopen_frame(f) || c.kind != (from_server ? CobKind::kSdoTx : CobKind::kSdoRx) ||
      f.len != 8)
    return std::nullopt;
  Sdo s;
  s.index = get_u16(&f.data[1]);
  s.sub = f.data[3];
  const std::uint8_t cmd = f.data[0];
  auto expedited_size = [](std::uint8_t b) -> std::uint8_t {
    // e = bit 1, s = bit 0, n = bits 2..3 (valid when s = 1)
    return (b & 0x01) ? static_cast<std::uint8_t>(4 - ((b >> 2) & 0x03)) : 4;
  };
  if (cmd == 0x80) {
    s.type = SdoType::kAbort;
    s.value = get_u32(&f.data[4]);
    return s;
  }
  if (from_server) {
    if (cmd == 0x60) {
      s.type = SdoType::kDownloadResponse;
      return s;
    }
    if ((cmd & 0xF2) == 0x42) {  // upload response, expedited
      s.type = SdoType::kUploadResponse;
      s.size = expedited_size(cmd);
    } else {
      return std::nullopt;  // segmented / block transfer: not supported here
    }
  } else {
    if (cmd == 0x40) {
      s.type = SdoType::kUploadRequest;
      return s;
    }
    if ((cmd & 0xF2) == 0x22) {  // download request, expedited
      s.type = SdoType::kDownloadRequest;
      s.size = expedited_size(cmd);
    } else {
      return std::nullopt;
    }
  }
  s.value = 0;
  for (std::uint8_t i = 0; i < s.size; ++i)
    s.value |= static_cast<std::uint32_t>(f.data[4 + i]) << (8 * i);
  return s;
}

const char* to_string(DriveState s) noexcept {
  switch (s) {
    case DriveState::kNotReadyToSwitchOn: return "not_ready_to_switch_on";
    case DriveState::kSwitchOnDisabled: return "switch_on_disabled";
    case DriveState::kReadyToSwitchOn: return "ready_to_switch_on";
    case DriveState::kSwitchedOn: return "switched_on";
    case DriveState::kOperationEnabled: return "operation_enabled";
    case DriveState::kQuickStopActive: return "quick_stop_active";
    case DriveState::kFaultReactionActive: return "fault_reaction_active";
    case DriveState::kFault: return "fault";
    case DriveState::kUnknown: break;
  }
  return "unknown";
}

DriveState state_from_statusword(std::uint16_t sw) noexcept {
  switch (sw & 0x4F) {
    case 0x00: return DriveState::kNotReadyToSwitchOn;
    case 0x40: return DriveState::kSwitchOnDisabled;
    case 0x0F: return DriveState::kFaultReactionActive;
    case 0x08: return DriveState::kFault;
    default: break;
  }
  switch (sw & 0x6F) {
    case 0x21: return DriveState::kReadyToSwitchOn;
    case 0x23: return DriveState::kSwitchedOn;
    case 0x27: return DriveState::kOperationEnabled;
    case 0x07: return DriveState::kQuickStopActive;
    default: return DriveState::kUnknown;
  }
}

std::uint16_t statusword_bits(DriveState s) noexcept {
  switch (s) {
    case DriveState::kNotReadyToSwitchOn: return 0x00;
    case DriveState::kSwitchOnDisabled: return 0x40;
    case DriveState::kReadyToSwitchOn: return 0x21;
    case DriveState::kSwitchedOn: return 0x23;
    case DriveState::kOperationEnabled: return 0x27;
    case DriveState::kQuickStopActive: return 0x07;
    case DriveState::kFaultReactionActive: return 0x0F;
    case DriveState::kFault: return 0x08;
    case DriveState::kUnknown: break;
  }
  return 0x00;
}

std::uint16_t controlword_toward_enabled(DriveState current) noexcept {
  switch (current) {
    case DriveState::kSwitchOnDisabled: return kCwShutdown;
    case DriveState::kReadyToSwitchOn: return kCwSwitchOn;
    case DriveState::kSwitchedOn:
    case DriveState::kOperationEnabled: return kCwEnableOperation;
    // Leaving a quick stop or a fault is never automatic: go through Switch On Disabled.
    case DriveState::kNotReadyToSwitchOn:
    case DriveState::kQuickStopActive:
    case DriveState::kFaultReactionActive:
    case DriveState::kFault:
    case DriveState::kUnknown: break;
  }
  return kCwDisableVoltage;
}

CwCommand decode_controlword(std::uint16_t cw, std::uint16_t previous) noexcept {
  if ((cw & 0x80) && !(previous & 0x80)) return CwCommand::kFaultReset;
  if (cw & 0x80) return CwCommand::kNone;  // bit 7 held high: no command (CiA 402 note)
  if ((cw & 0x02) == 0) return CwCommand::kDisableVoltage;
  if ((cw & 0x04) == 0) return CwCommand::kQuickStop;
  if ((cw & 0x01) == 0) return CwCommand::kShutdown;
  if ((cw & 0x08) == 0) return CwCommand::kSwitchOn;  // = disable operation in OpEn
  return CwCommand::kEnableOperation;
}

DriveState next_drive_state(DriveState s, CwCommand c) noexcept {
  using S = DriveState;
  using C = CwCommand;
  switch (s) {
    case S::kSwitchOnDisabled:
      return c == C::kShutdown ? S::kReadyToSwitchOn : s;  // 2
    case S::kReadyToSwitchOn:
      if (c == C::kSwitchOn || c == C::kEnableOperation) return S::kSwitchedOn;  // 3
      if (c == C::kDisableVoltage || c == C::kQuickStop) return S::kSwitchOnDisabled;  // 7
      return s;
    case S::kSwitchedOn:
      if (c == C::kEnableOperation) return S::kOperationEnabled;  // 4
      if (c == C::kShutdown) return S::kReadyToSwitchOn;            // 6
      if (c == C::kDisableVoltage || c == C::kQuickStop) return S::kSwitchOnDisabled;  // 10
      return s;
    case S::kOperationEnabled:
      if (c == C::kSwitchOn) return S::kSwitchedOn;                 // 5 (disable operation)
      if (c == C::kShutdown) return S::kReadyToSwitchOn;            // 8
      if (c == C::kDisableVoltage) return S::kSwitchOnDisabled;     // 9
      if (c == C::kQuickStop) return S::kQuickStopActive;           // 11
      return s;
    case S::kQuickStopActive:
      // 12. Transition 16 (back to Operation Enabled) is NOT offered: a master that has not
      // yet seen the quick stop keeps sending 0x0F and would re-enable the drive at once.
      if (c == C::kDisableVoltage) return S::kSwitchOnDisabled;
      return s;
    case S::kFault:
      return c == C::kFaultReset ? S::kSwitchOnDisabled : s;        // 15
    case S::kNotReadyToSwitchOn:
    case S::kFaultReactionActive:
    case S::kUnknown: break;
  }
  return s;
}

}  // namespace wavecue::canopen
