// Text forms of frames and error events (candump -L / cansend syntax). No allocation.
#include <cstdio>
#include <cstring>

#include "wavecue/can/frame.hpp"

namespace wavecue::can {

namespace {

// Appends to buf with truncation, tracking the length that would have been written.
struct Out {
  char* buf;
  std::size_t n;
  std::size_t len = 0;
  void put(char c) noexcept {
    if (len + 1 < n) buf[len] = c;
    ++len;
  }
  void str(const char* s) noexcept {
    while (*s != '\0') put(*s++);
  }
  void hex(std::uint32_t v, int digits) noexcept {
    static constexpr char kHex[] = "0123456789ABCDEF";
    for (int i = digits - 1; i >= 0; --i) put(kHex[(v >> (4 * i)) & 0xF]);
  }
  std::size_t finish() noexcept {
    if (n == 0) return 0;
    const std::size_t end = len < n ? len : n - 1;
    buf[end] = '\0';
    return end;
  }
};

int hexval(char c) noexcept {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

std::size_t format_frame(const Frame& f, char* buf, std::size_t n) noexcept {
  Out o{buf, n};
  if (f.extended) o.hex(f.id, 8); else o.hex(f.id, 3);
  o.put('#');
  if (f.fd) {
    o.put('#');
    o.hex((f.brs ? 1u : 0u) | (f.esi ? 2u : 0u), 1);
  } else if (f.rtr) {
    o.put('R');
    return o.finish();
  }
  const std::uint8_t len = f.len <= kMaxFdLen ? f.len : kMaxFdLen;
  for (std::uint8_t i = 0; i < len; ++i) o.hex(f.data[i], 2);
  return o.finish();
}

bool parse_frame(const char* text, Frame& out) noexcept {
  if (text == nullptr) return false;
  Frame f;
  const char* p = text;
  const char* hash = std::strchr(p, '#');
  if (hash == nullptr) return false;
  const auto idlen = static_cast<std::size_t>(hash - p);
  if (idlen != 3 && idlen != 8) return false;
  std::uint32_t id = 0;
  for (std::size_t i = 0; i < idlen; ++i) {
    const int v = hexval(p[i]);
    if (v < 0) return false;
    id = (id << 4) | static_cast<std::uint32_t>(v);
  }
  f.extended = idlen == 8;
  f.id = id;
  p = hash + 1;
  if (*p == '#') {  // FD: ##<flags nibble><data>
    f.fd = true;
    const int fl = hexval(p[1]);
    if (fl < 0) return false;
    f.brs = (fl & 1) != 0;
    f.esi = (fl & 2) != 0;
    p += 2;
  } else if (*p == 'R' || *p == 'r') {
    f.rtr = true;
    ++p;
    if (*p >= '0' && *p <= '8' && p[1] == '\0') {
      f.len = static_cast<std::uint8_t>(*p - '0');
      ++p;
    }
    if (*p != '\0') return false;
    if (!f.valid()) return false;
    out = f;
    return true;
  }
  std::size_t len = 0;
  while (*p != '\0') {
    if (*p == '.') { ++p; continue; }
    const int hi = hexval(p[0]);
    const int lo = p[1] != '\0' ? hexval(p[1]) : -1;
    if (hi < 0 || lo < 0) return false;
    if (len >= kMaxFdLen) return false;
    f.data[len++] = static_cast<std::uint8_t>(hi * 16 + lo);
    p += 2;
  }
  f.len = static_cast<std::uint8_t>(len);
  if (!f.valid()) return false;
  out = f;
  return true;
}

std::size_t describe(const CanEvent& e, char* buf, std::size_t n) noexcept {
  Out o{buf, n};
  bool first = true;
  auto item = [&](const char* s) {
    if (!first) o.str(", ");
    o.str(s);
    first = false;
  };
  if (e.bus_off()) item("bus-off");
  if (e.restarted()) item("restarted");
  if (e.controller(err::kCtrlTxPassive)) item("error-passive tx");
  if (e.controller(err::kCtrlRxPassive)) item("error-passive rx");
  if (e.controller(err::kCtrlTxWarning)) item("error-warning tx");
  if (e.controller(err::kCtrlRxWarning)) item("error-warning rx");
  if (e.back_to_active()) item("back to error-active");
  if (e.rx_overflow()) item("rx overflow");
  if (e.tx_overflow()) item("tx overflow");
  if ((e.error_class & err::kTxTimeout) != 0) item("tx timeout");
  if (e.lost_arbitration()) item("lost arbitration");
  if (e.protocol_error()) item("protocol violation");
  if ((e.error_class & err::kTransceiver) != 0) item("transceiver");
  if (e.no_ack()) item("no ack");
  if (e.bus_error()) item("bus error");
  if (first) item("error frame");
  if (e.has_counters()) {
    char tmp[40];
    std::snprintf(tmp, sizeof tmp, " (tec %u, rec %u)", static_cast<unsigned>(e.tx_error_count()),
                  static_cast<unsigned>(e.rx_error_count()));
    o.str(tmp);
  }
  return o.finish();
}

}  // namespace wavecue::can
