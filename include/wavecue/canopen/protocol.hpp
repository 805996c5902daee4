#pragma once
// CiA 301 / CiA 402 framing: the predefined connection set, NMT, heartbeat, EMCY, expedited
// SDO and the CiA 402 drive state machine (both sides: the master's view of the statusword
// and the drive's reaction to a controlword). Pure functions on Frame; no sockets, no clock.
//
// Predefined connection set (CiA 301 §7.3.5): COB-ID = function code + node id (1..127)
//   NMT 0x000   SYNC 0x080   EMCY 0x080+id   TPDO1 0x180+id  RPDO1 0x200+id
//   SDO tx (server->client) 0x580+id   SDO rx (client->server) 0x600+id   heartbeat 0x700+id
//
// Expedited SDO (CiA 301 §7.2.4.3): 8 bytes [cmd, index lo, index hi, sub, d0..d3]
//   download request  cmd = 0x23/0x27/0x2B/0x2F (4/3/2/1 bytes: 0x23 | (4-n)<<2)
//   download response 0x60;   upload request 0x40;   upload response 0x43/0x47/0x4B/0x4F
//   abort 0x80 with a 32-bit abort code in d0..d3.
//
// CiA 402 drive state machine (CiA 402-2 §7.3, states from the statusword):
//   mask 0x4F: 0x00 not ready to switch on, 0x40 switch on disabled, 0x08 fault, 0x0F fault
//   reaction active;  mask 0x6F: 0x21 ready to switch on, 0x23 switched on, 0x27 operation
//   enabled, 0x07 quick stop active.
//   Controlword commands: shutdown 0x06, switch on 0x07, enable operation 0x0F, disable
//   voltage 0x00 (bit 1 clear), quick stop 0x02 (bit 2 clear, bit 1 set), fault reset = a
//   rising edge of bit 7.

#include <array>
#include <cstdint>
#include <optional>

#include "wavecue/canopen/frame.hpp"

namespace wavecue::canopen {

// ---------------------------------------------------------------- COB-IDs
inline constexpr std::uint32_t kCobNmt = 0x000;
inline constexpr std::uint32_t kCobSync = 0x080;
inline constexpr std::uint32_t kCobEmcy = 0x080;
inline constexpr std::uint32_t kCobTpdo1 = 0x180;
inline constexpr std::uint32_t kCobRpdo1 = 0x200;
inline constexpr std::uint32_t kCobSdoTx = 0x580;  // server (drive) -> client (master)
inline constexpr std::uint32_t kCobSdoRx = 0x600;  // client (master) -> server (drive)
inline constexpr std::uint32_t kCobHeartbeat = 0x700;

/// What a received identifier is, per the predefined connection set.
enum class CobKind : std::uint8_t {
  kNmt, kSync, kEmcy, kTpdo1, kTpdo2, kTpdo3, kTpdo4, kRpdo1, kRpdo2, kRpdo3, kRpdo4,
  kSdoTx, kSdoRx, kHeartbeat, kUnknown
};
struct CobInfo {
  CobKind kind = CobKind::kUnknown;
  std::uint8_t node = 0;  // 1..127 for node-addressed objects, 0 otherwise
};
CobInfo classify(std::uint32_t id) noexcept;

// ---------------------------------------------------------------- NMT and heartbeat
enum class NmtCommand : std::uint8_t {
  kStart = 0x01, kStop = 0x02, kPreOperational = 0x80, kResetNode = 0x81, kResetComm = 0x82
};
enum class NmtState : std::uint8_t {
  kBootUp = 0x00, kStopped = 0x04, kOperational = 0x05, kPreOperational = 0x7F
};
Frame make_nmt(NmtCommand cs, std::uint8_t node /*0 = all*/) noexcept;
struct NmtRequest { NmtCommand cs; std::uint8_t node; };
std::optional<NmtRequest> parse_nmt(const Frame& f) noexcept;  // len must be 2, cs known

Frame make_heartbeat(std::uint8_t node, NmtState s) noexcept;
std::optional<NmtState> parse_heartbeat(const Frame& f) noexcept;  // len 1, state known

Frame make_sync() noexcept;  // 0 bytes (no counter: 0x1019 = 0)

// ---------------------------------------------------------------- EMCY
/// Error codes used here (CiA 301 Table 21, CiA 402 Annex).
inline constexpr std::uint16_t kEmcyNoError = 0x0000;
inline constexpr std::uint16_t kEmcyGeneric = 0x1000;
inline constexpr std::uint16_t kEmcyOverCurrent = 0x2310;
inline constexpr std::uint16_t kEmcyHeartbeat = 0x8130;      // life guard / heartbeat error
inline constexpr std::uint16_t kEmcyBusOffRecovered = 0x8140;
inline constexpr std::uint16_t kEmcyFollowingError = 0x8611;
inline constexpr std::uint16_t kEmcySyncLost = 0x8700;       // "sync controller" (watchdog)
inline constexpr std::uint16_t kEmcyPositionLimit = 0x8612;  // reference / end-stop limit

struct Emcy {
  std::uint8_t node = 0;
  std::uint16_t code = 0;
  std::uint8_t error_register = 0;  // 0x1001
  std::array<std::uint8_t, 5> vendor{};
};
Frame make_emcy(const Emcy& e) noexcept;
std::optional<Emcy> parse_emcy(const Frame& f) noexcept;  // len 8, node 1..127

// ---------------------------------------------------------------- SDO (expedited only)
inline constexpr std::uint32_t kSdoAbortToggle = 0x05030000;
inline constexpr std::uint32_t kSdoAbortTimeout = 0x05040000;
inline constexpr std::uint32_t kSdoAbortBadCommand = 0x05040001;
inline constexpr std::uint32_t kSdoAbortReadOnly = 0x06010002;
inline constexpr std::uint32_t kSdoAbortNoObject = 0x06020000;
inline constexpr std::uint32_t kSdoAbortLength = 0x06070010;
inline constexpr std::uint32_t kSdoAbortNoSub = 0x06090011;
inline constexpr std::uint32_t kSdoAbortRange = 0x06090030;
inline constexpr std::uint32_t kSdoAbortGeneral = 0x08000000;
inline constexpr std::uint32_t kSdoAbortState = 0x08000022;  // not in this device state

enum class SdoType : std::uint8_t {
  kDownloadRequest, kDownloadResponse, kUploadRequest, kUploadResponse, kAbort
};
struct Sdo {
  SdoType type = SdoType::kAbort;
  std::uint16_t index = 0;
  std::uint8_t sub = 0;
  std::uint8_t size = 0;      // 1..4 data bytes (download request, upload response)
  std::uint32_t value = 0;    // data, little-endian, or the abort code
};
/// Client -> server frame (0x600+node) or server -> client (0x580+node) per the type.
Frame make_sdo(std::uint8_t node, const Sdo& s) noexcept;
/// Parses an 8-byte SDO frame. `from_server` tells which direction's commands are valid.
std::optional<Sdo> parse_sdo(const Frame& f, bool from_server) noexcept;

// ---------------------------------------------------------------- CiA 402
inline constexpr std::uint16_t kCwShutdown = 0x0006;
inline constexpr std::uint16_t kCwSwitchOn = 0x0007;
inline constexpr std::uint16_t kCwEnableOperation = 0x000F;
inline constexpr std::uint16_t kCwDisableVoltage = 0x0000;
inline constexpr std::uint16_t kCwQuickStop = 0x0002;
inline constexpr std::uint16_t kCwFaultReset = 0x0080;

inline constexpr std::uint16_t kSwReadyToSwitchOn = 0x0001;
inline constexpr std::uint16_t kSwSwitchedOn = 0x0002;
inline constexpr std::uint16_t kSwOperationEnabled = 0x0004;
inline constexpr std::uint16_t kSwFault = 0x0008;
inline constexpr std::uint16_t kSwVoltageEnabled = 0x0010;
inline constexpr std::uint16_t kSwQuickStop = 0x0020;  // 0 = quick stop active
inline constexpr std::uint16_t kSwSwitchOnDisabled = 0x0040;
inline constexpr std::uint16_t kSwWarning = 0x0080;
inline constexpr std::uint16_t kSwRemote = 0x0200;
inline constexpr std::uint16_t kSwTargetReached = 0x0400;
inline constexpr std::uint16_t kSwInternalLimit = 0x0800;
inline constexpr std::uint16_t kSwFollowingError = 0x2000;  // CSP: bit 13

enum class DriveState : std::uint8_t {
  kNotReadyToSwitchOn, kSwitchOnDisabled, kReadyToSwitchOn, kSwitchedOn, kOperationEnabled,
  kQuickStopActive, kFaultReactionActive, kFault, kUnknown
};
const char* to_string(DriveState s) noexcept;

/// The state a statusword shows (the masks above).
DriveState state_from_statusword(std::uint16_t sw) noexcept;
/// The state bits (0x6F pattern) a drive puts in its statusword for a state.
std::uint16_t statusword_bits(DriveState s) noexcept;

/// The controlword that moves a drive from `current` one step toward Operation Enabled.
/// A fault needs an explicit reset (master side: `fault_reset_edge`), so from kFault it
/// returns kCwDisableVoltage unless asked to reset.
std::uint16_t controlword_toward_enabled(DriveState current) noexcept;

/// Drive side: the command a controlword means (CiA 402-2 Table 7.4).
enum class CwCommand : std::uint8_t {
  kShutdown, kSwitchOn, kEnableOperation, kDisableVoltage, kQuickStop, kDisableOperation,
  kFaultReset, kNone
};
/// `previous` is needed for the fault-reset rising edge of bit 7.
CwCommand decode_controlword(std::uint16_t cw, std::uint16_t previous) noexcept;

/// Drive side: the next state after a command (transitions 2..12, 15, 16 of CiA 402).
/// Faults (13, 14) are entered by the drive itself, not by a command. Quick stop option code
/// 6 is assumed (ramp down, stay in Quick Stop Active) but without transition 16: the only way
/// out is disable voltage (12), so a late 0x0F from the master cannot re-enable the drive.
DriveState next_drive_state(DriveState s, CwCommand c) noexcept;

}  // namespace wavecue::canopen
