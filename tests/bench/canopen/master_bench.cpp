// The master's per-cycle CPU: Master::cycle() (heartbeat check, timeouts, SYNC + 6 RPDOs into
// the batch) plus on_frame() for the 6 TPDOs of the previous SYNC. Target: < 20 us.
// The master is first brought to Operation Enabled against the emulated legs (in process),
// then the legs are taken away and their TPDOs replayed, so only the master's code is timed.
#include <benchmark/benchmark.h>

#include <cmath>

#include "sim.hpp"

using namespace wavecue;
using namespace wavecue::canopen;

namespace {

void run(benchmark::State& state, const char* layout_file) {
  test::Sim s(load_layout(std::string(WAVECUE_SOURCE_DIR) + "/" + layout_file));
  MasterCommand cmd;
  cmd.command = DriveCommand::kEnable;
  for (int i = 0; i < 400 && !s.master.all_enabled(); ++i) {
    cmd.setpoint_m = s.master.positions_m();
    s.cycle(cmd);
  }
  if (!s.master.all_enabled()) {
    state.SkipWithError("bring-up failed");
    return;
  }
  Frame tpdo[kLegCount];
  std::size_t bus[kLegCount];
  for (std::size_t i = 0; i < kLegCount; ++i) {
    const auto& b = s.layout.buses[s.layout.bus_of_leg[i]];
    bus[i] = s.layout.bus_of_leg[i];
    tpdo[i].id = static_cast<std::uint32_t>(0x180 + s.layout.node_ids[i]);
    tpdo[i].len = s.layout.tpdo_wire_len(b);
    tpdo[i].fd = b.fd;
    tpdo[i].brs = b.brs;
    put_u16(&tpdo[i].data[0], 0x0237);
  }
  TxBatch tx;
  time_ns t = s.t;
  double phase = 0;
  std::uint64_t k = 0;
  for (auto _ : state) {
    if (++k % 100 == 0)  // the drives' heartbeats (every 100 ms at 1 ms cycles)
      for (std::size_t i = 0; i < kLegCount; ++i)
        s.master.on_frame(bus[i], make_heartbeat(s.layout.node_ids[i], NmtState::kOperational),
                          t - 400'000);
    for (std::size_t i = 0; i < kLegCount; ++i) {
      put_i32(&tpdo[i].data[2], static_cast<std::int32_t>(600'000 + 1000 * std::sin(phase)));
      s.master.on_frame(bus[i], tpdo[i], t - 500'000);
    }
    for (std::size_t i = 0; i < kLegCount; ++i) cmd.setpoint_m[i] = 0.6 + 0.001 * std::sin(phase);
    benchmark::DoNotOptimize(s.master.cycle(t, cmd, tx));
    benchmark::DoNotOptimize(tx);
    t += s.layout.cycle_period_ns;
    phase += 0.001;
  }
  if (s.master.faults() != 0) state.SkipWithError("faults during the benchmark");
}

void BM_MasterCycle_FD(benchmark::State& st) { run(st, "config/can/fd_1m5m.yaml"); }
void BM_MasterCycle_TwoBus(benchmark::State& st) { run(st, "config/can/classical_2bus.yaml"); }

}  // namespace

BENCHMARK(BM_MasterCycle_FD);
BENCHMARK(BM_MasterCycle_TwoBus);
BENCHMARK_MAIN();
