// wavecue-can-probe IFACE [--fd]: opens a CAN interface with the transport and prints one JSON
// line about it ({"interface":"vcan0","ifindex":2,"fd":true}); on failure prints the
// transport's one-line message on stderr and exits 2. Used by the HIL tests to check the
// tool-level behaviour of bad input, and by people to check a rig's interface by hand.
#include <cstdio>
#include <cstring>
#include <exception>

#include "wavecue/can/socket.hpp"

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3 || (argc == 3 && std::strcmp(argv[2], "--fd") != 0)) {
    std::fprintf(stderr, "usage: wavecue-can-probe IFACE [--fd]\n");
    return 2;
  }
  try {
    wavecue::can::Options o;
    if (argc == 3) o.fd = wavecue::can::FdMode::required;
    auto s = wavecue::can::CanSocket::open(argv[1], o);
    std::printf("{\"interface\":\"%s\",\"ifindex\":%d,\"fd\":%s}\n", s->interface_name().c_str(),
                s->interface_index(), s->fd_enabled() ? "true" : "false");
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wavecue-can-probe: %s\n", e.what());
    return 2;
  }
}
