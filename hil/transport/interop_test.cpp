// HIL: bus interop with can-utils, both directions. What our transport sends, candump -L sees
// with the same id and payload; what cansend sends, our transport receives.
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "support.hpp"
#include "wavecue/can/socket.hpp"

namespace wavecue::can {
namespace {

std::vector<std::string> lines_of(const std::string& s) {
  std::vector<std::string> out;
  std::size_t a = 0;
  while (a < s.size()) {
    std::size_t b = s.find('\n', a);
    if (b == std::string::npos) b = s.size();
    if (b > a) out.push_back(s.substr(a, b - a));
    a = b + 1;
  }
  return out;
}

// "(1797200829.759438) vcan0 123#DEADBEEF" -> "123#DEADBEEF"
std::string frame_part(const std::string& line, const std::string& iface) {
  const std::string key = ") " + iface + " ";
  const auto p = line.find(key);
  return p == std::string::npos ? std::string() : line.substr(p + key.size());
}

TEST(CanInterop, CandumpSeesWhatWeSend) {
  Options o;
  o.fd = FdMode::required;
  auto tx = CanSocket::open("vcan0", o);
  const std::string log = hil::temp_path("candump.log");
  // stdbuf: candump's stdout is a file here; line buffering lets us see frames as they come.
  hil::Background dump({"stdbuf", "-oL", "candump", "-L", "vcan0"}, log);
  ASSERT_TRUE(dump.ok());
  // Wait until candump is listening: send a probe until it shows up in its log.
  Frame probe;
  probe.id = 0x7F0;
  ASSERT_TRUE(hil::wait_until(
      [&] {
        tx->send(probe);
        return hil::read_file(log).find("vcan0 7F0#") != std::string::npos;
      },
      20.0))
      << "candump never started";

  std::vector<Frame> frames;
  std::vector<std::string> expect;  // written by hand: can-utils' own text for each frame
  auto add = [&](Frame f, const char* text) {
    frames.push_back(f);
    expect.push_back(text);
  };
  Frame f;
  f.id = 0x123; f.len = 4; f.data[0] = 0xDE; f.data[1] = 0xAD; f.data[2] = 0xBE; f.data[3] = 0xEF;
  add(f, "123#DEADBEEF");
  f = Frame{}; f.id = 0x1ABCDEF0; f.extended = true; f.len = 2; f.data[0] = 0x00; f.data[1] = 0x11;
  add(f, "1ABCDEF0#0011");
  f = Frame{}; f.id = 0x080; f.len = 0;
  add(f, "080#");
  f = Frame{}; f.id = 0x605; f.len = 8;
  for (int i = 0; i < 8; ++i) f.data[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(0x40 + i);
  add(f, "605#4041424344454647");
  f = Frame{}; f.id = 0x456; f.rtr = true; f.len = 0;
  add(f, "456#R");
  f = Frame{}; f.id = 0x201; f.fd = true; f.brs = true; f.len = 12;
  for (int i = 0; i < 12; ++i) f.data[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(i);
  add(f, "201##1000102030405060708090A0B");
  f = Frame{}; f.id = 0x202; f.fd = true; f.len = 64;
  for (int i = 0; i < 64; ++i) f.data[static_cast<std::size_t>(i)] = 0xA5;
  std::string a5 = "202##0";
  for (int i = 0; i < 64; ++i) a5 += "A5";
  frames.push_back(f);
  expect.push_back(a5);
  Frame marker;
  marker.id = 0x7F1;
  frames.push_back(marker);
  ASSERT_EQ(tx->send(frames.data(), static_cast<int>(frames.size())), static_cast<int>(frames.size()));
  ASSERT_TRUE(hil::wait_until(
      [&] { return hil::read_file(log).find("vcan0 7F1#") != std::string::npos; }, 20.0));
  dump.stop();

  std::vector<std::string> seen;
  for (const auto& l : lines_of(hil::read_file(log))) {
    const std::string fp = frame_part(l, "vcan0");
    if (fp.rfind("7F0#", 0) == 0 || fp.rfind("7F1#", 0) == 0) continue;
    seen.push_back(fp);
  }
  ASSERT_EQ(seen.size(), expect.size()) << hil::read_file(log);
  for (std::size_t i = 0; i < expect.size(); ++i) {
    SCOPED_TRACE(i);
    std::string s = seen[i];
    // Newer can-utils also print CANFD_FDF (0x4) in the FD flags nibble: compare BRS/ESI only.
    const auto dd = s.find("##");
    if (dd != std::string::npos && dd + 2 < s.size()) {
      const int nib = std::stoi(s.substr(dd + 2, 1), nullptr, 16) & 0x3;
      s[dd + 2] = "0123"[nib];
    }
    EXPECT_EQ(s, expect[i]);
    // And our own text form agrees with can-utils'.
    char buf[160];
    format_frame(frames[i], buf, sizeof buf);
    EXPECT_EQ(std::string(buf), expect[i]);
  }
  std::remove(log.c_str());
}

TEST(CanInterop, WeReceiveWhatCansendSends) {
  Options o;
  o.fd = FdMode::required;
  auto rx = CanSocket::open("vcan0", o);
  struct Case {
    const char* text;
    std::uint32_t id;
    bool ext, rtr, fd, brs;
    std::vector<std::uint8_t> data;
  };
  const std::vector<Case> cases = {
      {"123#DEADBEEF", 0x123, false, false, false, false, {0xDE, 0xAD, 0xBE, 0xEF}},
      {"12345678#00FF", 0x12345678, true, false, false, false, {0x00, 0xFF}},
      {"7FF#", 0x7FF, false, false, false, false, {}},
      {"321#R", 0x321, false, true, false, false, {}},
      {"181#0102030405060708", 0x181, false, false, false, false, {1, 2, 3, 4, 5, 6, 7, 8}},
      {"301##1112233445566778899AABBCC", 0x301, false, false, true, true,
       {0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77, 0x88, 0x99, 0xAA, 0xBB, 0xCC}},
  };
  std::string cmd;
  for (const auto& c : cases) cmd += std::string("cansend vcan0 ") + c.text + " && ";
  cmd += "true";
  ASSERT_EQ(hil::sh(cmd), 0) << cmd;
  Frame got[16];
  int n = 0;
  const time_ns end = hil::mono_now() + 5 * kNsPerS;
  while (n < static_cast<int>(cases.size()) && hil::mono_now() < end) {
    const int r = rx->receive_wait(got + n, 16 - n, 100 * kNsPerMs);
    ASSERT_GE(r, 0);
    n += r;
  }
  ASSERT_EQ(n, static_cast<int>(cases.size()));
  for (std::size_t i = 0; i < cases.size(); ++i) {
    SCOPED_TRACE(cases[i].text);
    const Frame& g = got[i];
    EXPECT_EQ(g.id, cases[i].id);
    EXPECT_EQ(g.extended, cases[i].ext);
    EXPECT_EQ(g.rtr, cases[i].rtr);
    EXPECT_EQ(g.fd, cases[i].fd);
    EXPECT_EQ(g.brs, cases[i].brs);
    if (!g.rtr) {
      ASSERT_EQ(g.len, cases[i].data.size());
      EXPECT_EQ(0, std::memcmp(g.data.data(), cases[i].data.data(), g.len));
    }
    // parse_frame reads cansend syntax the same way the kernel got it.
    Frame p;
    ASSERT_TRUE(parse_frame(cases[i].text, p));
    EXPECT_EQ(p.id, g.id);
    EXPECT_EQ(p.len, g.rtr ? p.len : g.len);
    EXPECT_EQ(p.fd, g.fd);
  }
}

TEST(CanInterop, ParseFrameRefusesGarbage) {
  Frame f;
  for (const char* bad : {"", "123", "12#00", "1234#00", "XYZ#00", "123#0", "123#GG", "800#00",
                          "123#000102030405060708", "123##1" "00112233445566778899AABBCC",
                          "123##X00"}) {
    SCOPED_TRACE(bad);
    EXPECT_FALSE(parse_frame(bad, f));
  }
}

}  // namespace
}  // namespace wavecue::can
