#pragma once
// In-process bench for unit tests: the master and six emulated legs exchange frames
// directly (no socket), frame by frame, on a fake clock.
#include <vector>

#include "wavecue/canopen/master.hpp"
#include "wavecue/drives/leg.hpp"

namespace wavecue::canopen::test {

inline drives::LegParams leg_params_for(const Layout& l, std::size_t leg) {
  drives::LegParams p;
  const auto& b = l.buses[l.bus_of_leg[leg]];
  p.fd = b.fd;
  p.brs = b.brs;
  p.initial_stroke_m = 0.02 + 0.01 * static_cast<double>(leg);
  p.watchdog_ms = 5.0 * static_cast<double>(l.cycle_period_ns) / 1e6;
  return p;
}

struct Sim {
  explicit Sim(const Layout& l) : layout(l), master(l) {
    for (std::size_t i = 0; i < kLegCount; ++i)
      legs.emplace_back(l.node_ids[i], leg_params_for(l, i));
    for (auto& leg : legs) leg.power_on(0);
    t = 1 * kNsPerMs;
  }
  Layout layout;
  Master master;
  std::vector<drives::Leg> legs;
  time_ns t = 0;
  bool master_alive = true;
  TxBatch tx;
  std::vector<Frame> sniffed;  // every frame on bus 0, for tests that look at the traffic
  bool sniff = false;

  std::size_t bus_of(std::size_t leg) const { return layout.bus_of_leg[leg]; }

  void deliver_from_legs(time_ns when) {
    for (std::size_t i = 0; i < legs.size(); ++i) {
      FrameList<64> out;
      legs[i].step(when, out);
      for (std::size_t k = 0; k < out.count; ++k) {
        if (sniff && bus_of(i) == 0) sniffed.push_back(out.frames[k]);
        if (master_alive) master.on_frame(bus_of(i), out.frames[k], when);
      }
    }
  }

  /// One cycle: master sends at t, legs receive at t + 20 us, answer, physics to t + period.
  void cycle(const MasterCommand& cmd) {
    if (master_alive) {
      master.cycle(t, cmd, tx);
      for (std::size_t b = 0; b < layout.buses.size(); ++b)
        for (std::size_t k = 0; k < tx[b].count; ++k) {
          if (sniff && b == 0) sniffed.push_back(tx[b].frames[k]);
          for (std::size_t i = 0; i < legs.size(); ++i)
            if (bus_of(i) == b) legs[i].on_frame(tx[b].frames[k], t + 20 * kNsPerUs);
        }
    }
    deliver_from_legs(t + 200 * kNsPerUs);
    deliver_from_legs(t + layout.cycle_period_ns - 1);
    t += layout.cycle_period_ns;
  }

  /// Runs cycles until pred() or max cycles; returns cycles run (max+1 if never).
  template <class Pred>
  int run_until(const MasterCommand& cmd, Pred pred, int max) {
    for (int i = 0; i < max; ++i) {
      if (pred()) return i;
      cycle(cmd);
    }
    return pred() ? max : max + 1;
  }
};

}  // namespace wavecue::canopen::test
