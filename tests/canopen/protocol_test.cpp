// CiA 301 / 402 codecs, frame by frame.
#include <gtest/gtest.h>

#include "wavecue/canopen/protocol.hpp"

using namespace wavecue::canopen;

TEST(Cob, ClassifiesThePredefinedConnectionSet) {
  struct Row { std::uint32_t id; CobKind kind; std::uint8_t node; };
  const Row rows[] = {
      {0x000, CobKind::kNmt, 0},       {0x080, CobKind::kSync, 0},
      {0x085, CobKind::kEmcy, 5},      {0x181, CobKind::kTpdo1, 1},
      {0x286, CobKind::kTpdo2, 6},     {0x201, CobKind::kRpdo1, 1},
      {0x57F, CobKind::kRpdo4, 127},   {0x583, CobKind::kSdoTx, 3},
      {0x603, CobKind::kSdoRx, 3},     {0x77F, CobKind::kHeartbeat, 127},
      {0x700, CobKind::kUnknown, 0},   {0x7E5, CobKind::kUnknown, 0},
      {0x800, CobKind::kUnknown, 0},   {0x100, CobKind::kUnknown, 0},
  };
  for (const Row& r : rows) {
    const CobInfo c = classify(r.id);
    EXPECT_EQ(c.kind, r.kind) << std::hex << r.id;
    EXPECT_EQ(c.node, r.node) << std::hex << r.id;
  }
}

TEST(Nmt, EncodesAndRefusesGarbage) {
  const Frame f = make_nmt(NmtCommand::kResetNode, 0);
  EXPECT_EQ(f.id, 0u);
  ASSERT_EQ(f.len, 2);
  EXPECT_EQ(f.data[0], 0x81);
  EXPECT_EQ(f.data[1], 0);
  ASSERT_TRUE(parse_nmt(f));
  EXPECT_EQ(parse_nmt(f)->cs, NmtCommand::kResetNode);
  Frame bad = f;
  bad.data[0] = 0x33;
  EXPECT_FALSE(parse_nmt(bad));
  bad = f;
  bad.len = 3;
  EXPECT_FALSE(parse_nmt(bad));
  bad = f;
  bad.extended = true;
  EXPECT_FALSE(parse_nmt(bad));
}

TEST(Heartbeat, EncodesStates) {
  const Frame f = make_heartbeat(4, NmtState::kOperational);
  EXPECT_EQ(f.id, 0x704u);
  EXPECT_EQ(f.len, 1);
  EXPECT_EQ(f.data[0], 0x05);
  EXPECT_EQ(*parse_heartbeat(f), NmtState::kOperational);
  EXPECT_EQ(*parse_heartbeat(make_heartbeat(4, NmtState::kBootUp)), NmtState::kBootUp);
  Frame bad = f;
  bad.data[0] = 0x06;
  EXPECT_FALSE(parse_heartbeat(bad));
  bad = f;
  bad.len = 0;
  EXPECT_FALSE(parse_heartbeat(bad));
}

TEST(Emcy, RoundTrip) {
  Emcy e;
  e.node = 3;
  e.code = kEmcyFollowingError;
  e.error_register = 0x01;
  const Frame f = make_emcy(e);
  EXPECT_EQ(f.id, 0x083u);
  EXPECT_EQ(f.len, 8);
  EXPECT_EQ(f.data[0], 0x11);
  EXPECT_EQ(f.data[1], 0x86);
  const auto p = parse_emcy(f);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->code, kEmcyFollowingError);
  EXPECT_EQ(p->node, 3);
  Frame bad = f;
  bad.len = 7;
  EXPECT_FALSE(parse_emcy(bad));
}

TEST(Sdo, ExpeditedDownloadCommandBytes) {
  // CiA 301: 0x23 = 4 bytes, 0x27 = 3, 0x2B = 2, 0x2F = 1.
  const std::uint8_t expect[] = {0x2F, 0x2B, 0x27, 0x23};
  for (std::uint8_t n = 1; n <= 4; ++n) {
    const Frame f = make_sdo(2, Sdo{SdoType::kDownloadRequest, 0x6060, 0, n, 0x08});
    EXPECT_EQ(f.id, 0x602u);
    EXPECT_EQ(f.len, 8);
    EXPECT_EQ(f.data[0], expect[n - 1]);
    EXPECT_EQ(f.data[1], 0x60);
    EXPECT_EQ(f.data[2], 0x60);
    const auto p = parse_sdo(f, false);
    ASSERT_TRUE(p);
    EXPECT_EQ(p->type, SdoType::kDownloadRequest);
    EXPECT_EQ(p->size, n);
    EXPECT_EQ(p->value, 0x08u);
  }
  const Frame w = make_sdo(2, Sdo{SdoType::kDownloadRequest, 0x1600, 1, 4, 0x607A0020});
  EXPECT_EQ(w.data[4], 0x20);
  EXPECT_EQ(w.data[5], 0x00);
  EXPECT_EQ(w.data[6], 0x7A);
  EXPECT_EQ(w.data[7], 0x60);
}

TEST(Sdo, ResponsesAndAbort) {
  const Frame r = make_sdo(2, Sdo{SdoType::kDownloadResponse, 0x1017, 0, 0, 0});
  EXPECT_EQ(r.id, 0x582u);
  EXPECT_EQ(r.data[0], 0x60);
  EXPECT_EQ(parse_sdo(r, true)->type, SdoType::kDownloadResponse);
  EXPECT_FALSE(parse_sdo(r, false));  // wrong direction
  const Frame a = make_sdo(2, Sdo{SdoType::kAbort, 0x6060, 0, 0, kSdoAbortRange});
  EXPECT_EQ(a.data[0], 0x80);
  const auto pa = parse_sdo(a, true);
  ASSERT_TRUE(pa);
  EXPECT_EQ(pa->type, SdoType::kAbort);
  EXPECT_EQ(pa->value, kSdoAbortRange);
  const Frame u = make_sdo(2, Sdo{SdoType::kUploadResponse, 0x6041, 0, 2, 0x0237});
  EXPECT_EQ(u.data[0], 0x4B);
  EXPECT_EQ(parse_sdo(u, true)->value, 0x0237u);
  Frame seg = r;
  seg.data[0] = 0x41;  // segmented upload response: not supported
  EXPECT_FALSE(parse_sdo(seg, true));
}

TEST(Cia402, StatuswordPatterns) {
  EXPECT_EQ(state_from_statusword(0x0000), DriveState::kNotReadyToSwitchOn);
  EXPECT_EQ(state_from_statusword(0x0250), DriveState::kSwitchOnDisabled);
  EXPECT_EQ(state_from_statusword(0x0231), DriveState::kReadyToSwitchOn);
  EXPECT_EQ(state_from_statusword(0x0233), DriveState::kSwitchedOn);
  EXPECT_EQ(state_from_statusword(0x0637), DriveState::kOperationEnabled);
  EXPECT_EQ(state_from_statusword(0x0217), DriveState::kQuickStopActive);
  EXPECT_EQ(state_from_statusword(0x021F), DriveState::kFaultReactionActive);
  EXPECT_EQ(state_from_statusword(0x2218), DriveState::kFault);
  for (auto s : {DriveState::kSwitchOnDisabled, DriveState::kReadyToSwitchOn,
                 DriveState::kSwitchedOn, DriveState::kOperationEnabled,
                 DriveState::kQuickStopActive, DriveState::kFault,
                 DriveState::kFaultReactionActive})
    EXPECT_EQ(state_from_statusword(statusword_bits(s) | 0x0210), s) << to_string(s);
}

TEST(Cia402, ControlwordCommands) {
  EXPECT_EQ(decode_controlword(0x06, 0), CwCommand::kShutdown);
  EXPECT_EQ(decode_controlword(0x07, 0), CwCommand::kSwitchOn);
  EXPECT_EQ(decode_controlword(0x0F, 0), CwCommand::kEnableOperation);
  EXPECT_EQ(decode_controlword(0x00, 0), CwCommand::kDisableVoltage);
  EXPECT_EQ(decode_controlword(0x02, 0), CwCommand::kQuickStop);
  EXPECT_EQ(decode_controlword(0x0B, 0), CwCommand::kQuickStop);
  EXPECT_EQ(decode_controlword(0x80, 0x00), CwCommand::kFaultReset);
  EXPECT_EQ(decode_controlword(0x80, 0x80), CwCommand::kNone);  // no edge
}

TEST(Cia402, MasterWalksDriveToOperationEnabled) {
  DriveState s = DriveState::kSwitchOnDisabled;
  std::uint16_t prev = 0;
  for (int i = 0; i < 5 && s != DriveState::kOperationEnabled; ++i) {
    const std::uint16_t cw = controlword_toward_enabled(s);
    s = next_drive_state(s, decode_controlword(cw, prev));
    prev = cw;
  }
  EXPECT_EQ(s, DriveState::kOperationEnabled);
}

TEST(Cia402, Transitions) {
  using S = DriveState;
  using C = CwCommand;
  EXPECT_EQ(next_drive_state(S::kOperationEnabled, C::kQuickStop), S::kQuickStopActive);  // 11
  EXPECT_EQ(next_drive_state(S::kQuickStopActive, C::kDisableVoltage), S::kSwitchOnDisabled);
  EXPECT_EQ(next_drive_state(S::kQuickStopActive, C::kEnableOperation), S::kQuickStopActive);
  EXPECT_EQ(next_drive_state(S::kOperationEnabled, C::kDisableVoltage), S::kSwitchOnDisabled);
  EXPECT_EQ(next_drive_state(S::kOperationEnabled, C::kSwitchOn), S::kSwitchedOn);  // 5
  EXPECT_EQ(next_drive_state(S::kSwitchedOn, C::kShutdown), S::kReadyToSwitchOn);   // 6
  EXPECT_EQ(next_drive_state(S::kFault, C::kEnableOperation), S::kFault);  // needs reset
  EXPECT_EQ(next_drive_state(S::kFault, C::kFaultReset), S::kSwitchOnDisabled);  // 15
  EXPECT_EQ(next_drive_state(S::kSwitchOnDisabled, C::kEnableOperation), S::kSwitchOnDisabled);
  // Leaving quick stop is never automatic from the master's walk.
  EXPECT_EQ(controlword_toward_enabled(S::kQuickStopActive), kCwDisableVoltage);
  EXPECT_EQ(controlword_toward_enabled(S::kFault), kCwDisableVoltage);
}
