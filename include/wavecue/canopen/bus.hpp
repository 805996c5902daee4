#pragma once
// The master on SocketCAN: one CanSocket per bus of the layout. step() is the whole cycle
// the real-time thread runs: take every queued frame (one recvmmsg per bus) into the master,
// run Master::cycle(), send the batch (one sendmmsg per bus: SYNC + RPDOs together).
// open() allocates; step() is noexcept and allocation-free.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "wavecue/can/socket.hpp"
#include "wavecue/canopen/master.hpp"

namespace wavecue::canopen {

struct BusCounters {
  std::uint64_t steps = 0;
  std::uint64_t tx_short = 0;       // frames the kernel did not take (ENOBUFS, ...)
  std::uint64_t rx_errors = 0;      // receive() failures
  std::uint64_t can_events = 0;     // CAN error frames (bus-off, error-passive, ...)
  std::uint64_t bus_off_events = 0;
};

class MasterBus {
 public:
  /// `ifaces[i]` is the interface for layout bus i (defaults: the layout's bus names).
  MasterBus(const Layout& layout, const std::vector<std::string>& ifaces);

  /// One cycle at `now` (CLOCK_MONOTONIC ns). noexcept, no allocation.
  void step(time_ns now, const MasterCommand& cmd) noexcept;

  Master& master() noexcept { return master_; }
  const Master& master() const noexcept { return master_; }
  const BusCounters& counters() const noexcept { return counters_; }
  can::Stats socket_stats(std::size_t bus) const noexcept { return sockets_[bus]->stats(); }

 private:
  Master master_;
  std::vector<std::unique_ptr<can::CanSocket>> sockets_;
  std::array<can::Frame, 64> rx_{};
  std::array<can::CanEvent, 16> events_{};
  TxBatch tx_{};
  BusCounters counters_;
};

}  // namespace wavecue::canopen
