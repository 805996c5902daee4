// The master on SocketCAN (see bus.hpp).
#include "wavecue/canopen/bus.hpp"

#include <stdexcept>

namespace wavecue::canopen {

MasterBus::MasterBus(const Layout& layout, const std::vector<std::string>& ifaces)
    : master_(layout) {
  for (std::size_t b = 0; b < layout.buses.size(); ++b) {
    const std::string name = b < ifaces.size() && !ifaces[b].empty() ? ifaces[b] : layout.buses[b].name;
    can::Options o;
    o.fd = layout.buses[b].fd ? can::FdMode::required : can::FdMode::auto_;
    o.max_batch = 64;
    o.clock = can::TimestampClock::monotonic;
    sockets_.push_back(can::CanSocket::open(name, o));
  }
}

void MasterBus::step(time_ns now, const MasterCommand& cmd) noexcept {
  ++counters_.steps;
  for (std::size_t b = 0; b < sockets_.size(); ++b) {
    // Bounded: at most 4 batches of 64 frames per bus per cycle (far above the ~10 expected).
    for (int round = 0; round < 4; ++round) {
      const int n = sockets_[b]->receive(rx_.data(), static_cast<int>(rx_.size()));
      if (n < 0) {
        ++counters_.rx_errors;
        break;
      }
      for (int i = 0; i < n; ++i) {
        // The master's timeouts run on the cycle's own clock (`now`): one clock for all buses,
        // resolution one cycle. The kernel stamp stays in the frame for logs.
        master_.on_frame(b, rx_[static_cast<std::size_t>(i)], now);
      }
      if (n < static_cast<int>(rx_.size())) break;
    }
    const int ne = sockets_[b]->take_events(events_.data(), static_cast<int>(events_.size()));
    for (int i = 0; i < ne; ++i) {
      ++counters_.can_events;
      if (events_[static_cast<std::size_t>(i)].bus_off()) ++counters_.bus_off_events;
    }
  }
  master_.cycle(now, cmd, tx_);
  for (std::size_t b = 0; b < sockets_.size(); ++b) {
    const auto n = static_cast<int>(tx_[b].count);
    if (n == 0) continue;
    const int sent = sockets_[b]->send(tx_[b].frames.data(), n);
    if (sent < n) counters_.tx_short += static_cast<std::uint64_t>(n - (sent < 0 ? 0 : sent));
  }
}

}  // namespace wavecue::canopen
