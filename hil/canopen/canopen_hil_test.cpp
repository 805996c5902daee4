// The CANopen master against the six emulated legs on vcan, in a real kernel (the vcan bench).
//
// Processes (kept few: inside user-mode-linux every system call costs 50-100 us and there
// is one CPU): this test (the master, in process, or in a forked child for the SIGKILL case),
// the legs (a forked child running drives::run_drives, the code of `wavecue drives`) and
// `candump -L` recording every frame. The cycle period is the layout's natively and is
// stretched inside user-mode-linux (WAVECUE_HIL_PERIOD_US overrides both); the summary says
// which. Every test keeps its candump log and a JSON summary in
// <build>/hil-artifacts/canopen/<test>/.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "wavecue/canopen/bus.hpp"
#include "wavecue/drives/bench.hpp"

using namespace wavecue;
using namespace wavecue::canopen;
using nlohmann::json;

namespace {

time_ns mono_now() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<time_ns>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
}

void sleep_until(time_ns t) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t / kNsPerS);
  ts.tv_nsec = static_cast<long>(t % kNsPerS);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

bool in_uml() {
  std::ifstream f("/proc/cpuinfo");
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string s = ss.str();
  return s.find("User Mode Linux") != std::string::npos || s.find("UML") != std::string::npos;
}

time_ns hil_period(const Layout& l) {
  if (const char* e = std::getenv("WAVECUE_HIL_PERIOD_US")) return std::atol(e) * kNsPerUs;
  return in_uml() ? std::max<time_ns>(l.cycle_period_ns, 50 * kNsPerMs) : l.cycle_period_ns;
}

std::string artifacts_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string d = std::string(WAVECUE_HIL_ARTIFACTS) + "/" + info->name();
  std::filesystem::create_directories(d);
  return d;
}

pid_t spawn_sh(const std::string& cmd) {
  const pid_t p = fork();
  if (p == 0) {
    setpgid(0, 0);
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return p;
}

void stop_child(pid_t p, int sig = SIGTERM) {
  if (p <= 0) return;
  kill(p, sig);
  int st = 0;
  waitpid(p, &st, 0);
}

json read_json(const std::string& path) {
  std::ifstream f(path);
  if (!f) return json();
  try {
    return json::parse(f);
  } catch (...) {
    return json();
  }
}

/// One bench run: candump, the legs in a child process, and a master.
struct BenchRun {
  Layout layout;
  time_ns period = 0;
  std::string dir;
  std::vector<std::string> ifaces;
  pid_t candump = -1, legs = -1;
  std::string control;
  json summary;  // what the run reports (written to dir/summary.json at the end)
  bool dbc_ok = false;

  BenchRun(const std::string& layout_file, const std::vector<std::string>& extra_inject = {}) {
    layout = load_layout(layout_file);
    period = hil_period(layout);
    const bool stretched = period > layout.cycle_period_ns;
    layout.cycle_period_ns = period;  // the same frames, only slower (stretched in UML)
    if (stretched) {
      // One virtual CPU shared by three processes: scheduling gaps of 100+ ms happen there,
      // so the heartbeat timeouts are widened with the cycle (the frames stay the same).
      // Seen here with a load average of 14-16 on 2 cores: stalls of the whole user-mode-linux
      // process of up to 1.25 s. So: 3 s heartbeat timeouts, 20 SYNCs before "TPDO lost".
      layout.heartbeat_consumer_ms = std::max(layout.heartbeat_consumer_ms, 3000);
      layout.drive_master_timeout_ms = std::max(layout.drive_master_timeout_ms, 3000);
      layout.tpdo_lost_cycles = std::max(layout.tpdo_lost_cycles, 20);
    }
    summary["stretched"] = stretched;
    dir = artifacts_dir();
    ifaces = layout.buses.size() == 2 ? std::vector<std::string>{"vcan0", "vcan1"}
                                      : std::vector<std::string>{"vcan0"};
    summary["layout"] = layout.name;
    summary["layout_file"] = layout_file;
    summary["mode"] = in_uml() ? "user-mode-linux" : "native";
    summary["period_us"] = period / kNsPerUs;
    std::string dump = "exec candump -L";
    for (const auto& i : ifaces) dump += " " + i;
    candump = spawn_sh(dump + " > " + dir + "/candump.log");
    control = dir + "/control.sock";
    drives::DrivesOptions o;
    o.layout = layout;
    o.ifaces = ifaces;
    o.legs = drives::load_legs_config("config/can/legs.yaml");
    for (const auto& s : extra_inject) o.legs.inject.push_back(drives::parse_injection(s));
    o.period_override_ns = period;
    o.summary_path = dir + "/legs.json";
    o.control_path = control;
    usleep(200'000);  // candump up
    legs = fork();
    if (legs == 0) {
      int rc = 1;
      try {
        rc = drives::run_drives(o);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "legs: %s\n", e.what());
      }
      _exit(rc);
    }
    usleep(300'000);  // legs up (their boot-up messages are before the master's reset)
  }

  void inject(const std::string& msg) {
    const int s = ::socket(AF_UNIX, SOCK_DGRAM, 0);
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    std::snprintf(a.sun_path, sizeof a.sun_path, "%s", control.c_str());
    const auto n = ::sendto(s, msg.data(), msg.size(), 0, reinterpret_cast<sockaddr*>(&a), sizeof a);
    ::close(s);
    EXPECT_EQ(n, static_cast<ssize_t>(msg.size())) << "control socket " << control;
  }

  /// Stops the legs (their JSON summary) and candump; writes summary.json.
  json finish() {
    stop_child(legs);
    legs = -1;
    usleep(100'000);
    stop_child(candump);
    candump = -1;
    json l = read_json(dir + "/legs.json");
    summary["legs"] = l;
    // The recorded log decodes with the DBC (config/can/decode_log.py: no cantools in Debian).
    const std::string dec = "/usr/bin/python3 config/can/decode_log.py --check --quiet " + dir +
                            "/candump.log 2> " + dir + "/dbc_decode.txt";
    const int rc = std::system(dec.c_str());
    dbc_ok = rc == 0;
    summary["dbc_decode_ok"] = dbc_ok;
    std::ofstream(dir + "/summary.json") << summary.dump(2) << "\n";
    return l;
  }
  ~BenchRun() {
    if (legs > 0) stop_child(legs, SIGKILL);
    if (candump > 0) stop_child(candump);
  }
};

/// The master's loop, in this process: absolute-time cycles; counts late cycles.
struct MasterLoop {
  MasterBus bus;
  time_ns period;
  time_ns next;
  std::uint64_t late = 0, cycles = 0;
  MasterLoop(const BenchRun& r) : bus(r.layout, r.ifaces), period(r.period), next(mono_now()) {}
  void cycle(const MasterCommand& cmd) {
    sleep_until(next);
    const time_ns now = mono_now();
    if (now - next > period / 2) ++late;
    bus.step(now, cmd);
    ++cycles;
    next += period;
    if (now > next) next = now + period;  // late: start again from now, never burst SYNCs
  }
  const Master& m() const { return bus.master(); }
  /// Enable until all drives are Operation Enabled (or timeout); holds positions meanwhile.
  bool bring_up(double timeout_s) {
    MasterCommand c;
    c.command = DriveCommand::kEnable;
    const time_ns end = mono_now() + static_cast<time_ns>(timeout_s * 1e9);
    while (mono_now() < end) {
      c.setpoint_m = m().positions_m();
      cycle(c);
      if (m().all_enabled()) return true;
    }
    return false;
  }
};

json master_json(const MasterLoop& ml) {
  const Master& m = ml.m();
  json j;
  j["phase"] = to_string(m.phase());
  j["cycles"] = ml.cycles;
  j["late_cycles"] = ml.late;
  const auto& c = m.counters();
  j["counters"] = {{"tx", c.tx_frames}, {"rx", c.rx_frames}, {"rx_tpdo", c.rx_tpdo},
                   {"rx_emcy", c.rx_emcy}, {"rx_bad_length", c.rx_bad_length},
                   {"rx_unknown_id", c.rx_unknown_id}, {"rx_spoofed", c.rx_spoofed},
                   {"rx_unexpected", c.rx_unexpected}, {"tx_overflow", c.tx_overflow},
                   {"tx_short", ml.bus.counters().tx_short}};
  for (std::size_t i = 0; i < kLegCount; ++i) {
    const auto& d = m.drive(i);
    j["drives"].push_back({{"node", d.node}, {"state", to_string(d.state)},
                           {"faults", d.faults}, {"last_emcy", d.last_emcy_code},
                           {"position_m", d.position_m}});
  }
  return j;
}

LegLengths sine(const LegLengths& base, double t, double amp, double f_hz) {
  LegLengths sp = base;
  for (std::size_t i = 0; i < kLegCount; ++i)
    sp[i] += amp * (0.6 + 0.08 * static_cast<double>(i)) *
             (1 - std::cos(2 * std::numbers::pi * f_hz * t));
  return sp;
}

}  // namespace

TEST(HilCanopen, BringUpAndMotion) {
  BenchRun r("config/can/classical_2bus.yaml");
  MasterLoop ml(r);
  const time_ns t_start = mono_now();
  ASSERT_TRUE(ml.bring_up(20.0)) << master_json(ml).dump(2);
  r.summary["bring_up_s"] = to_seconds(mono_now() - t_start);
  // A synthetic trajectory (the controller is not in this test): 0.5 Hz, up to ~0.1 m.
  const LegLengths base = ml.m().positions_m();
  const double amp = 0.05, f = 0.5;
  const double v_peak = amp * 1.0 * 2 * std::numbers::pi * f;  // largest leg: ~0.16 m/s
  // Lag: the target sent in cycle n is the drive's setpoint at SYNC n+1 and its answer is
  // read in cycle n+2, plus the loop's own lag (~1/(2 pi 15 Hz)).
  const double tol = v_peak * (3 * to_seconds(r.period) + 0.012) + 0.002;
  double worst = 0;
  std::vector<LegLengths> sent;
  const int n = static_cast<int>(4.0 / to_seconds(r.period));
  for (int k = 0; k < n; ++k) {
    MasterCommand c;
    c.command = DriveCommand::kEnable;
    c.setpoint_m = sine(base, k * to_seconds(r.period), amp, f);
    sent.push_back(c.setpoint_m);
    ml.cycle(c);
    if (k > 10) {
      // Compare what the drives report with what was asked two cycles before.
      const LegLengths& asked = sent[static_cast<std::size_t>(k - 2)];
      for (std::size_t i = 0; i < kLegCount; ++i)
        worst = std::max(worst, std::abs(ml.m().drive(i).position_m - asked[i]));
    }
  }
  r.summary["master"] = master_json(ml);
  r.summary["tracking_worst_m"] = worst;
  r.summary["tracking_tolerance_m"] = tol;
  r.finish();
  EXPECT_EQ(ml.m().faults(), 0u) << r.summary.dump(2);
  EXPECT_TRUE(ml.m().all_enabled());
  EXPECT_LT(worst, tol);
  EXPECT_TRUE(r.dbc_ok) << "a frame of the log is not in config/can/wavecue_canopen.dbc";
}

TEST(HilCanopen, InjectedFaultsAreReported) {
  BenchRun r("config/can/fd_1m5m.yaml");
  MasterLoop ml(r);
  ASSERT_TRUE(ml.bring_up(20.0)) << master_json(ml).dump(2);
  MasterCommand hold;
  hold.command = DriveCommand::kEnable;
  hold.setpoint_m = ml.m().positions_m();
  auto run_for = [&](double s) {
    const time_ns end = mono_now() + static_cast<time_ns>(s * 1e9);
    while (mono_now() < end) ml.cycle(hold);
  };
  run_for(0.3);
  ASSERT_EQ(ml.m().faults(), 0u);
  r.inject("1 fault 8976");            // leg 1: over-current 0x2310
  r.inject("2 silent_heartbeat");      // leg 2: heartbeat stops
  r.inject("3 lose_frames 1.0");       // leg 3: every frame lost
  // Inside user-mode-linux the timeouts are stretched (3 s heartbeat, 20 SYNCs): wait longer.
  const bool uml = in_uml();
  r.inject(uml ? "4 bus_off 0 2500" : "4 bus_off 0 600");  // leg 4: bus-off, then recovers
  run_for(uml ? 4.5 : 1.2);
  json j = master_json(ml);
  r.summary["master"] = j;
  const auto& m = ml.m();
  EXPECT_TRUE(m.drive(1).faults & fault::kEmcy) << j.dump(2);
  EXPECT_TRUE(m.drive(1).faults & fault::kStatusword);
  EXPECT_EQ(m.drive(1).last_emcy_code, 0x2310);
  EXPECT_TRUE(m.drive(2).faults & fault::kHeartbeatLost);
  EXPECT_FALSE(m.drive(2).faults & fault::kTpdoLost);  // its PDOs still flow
  EXPECT_TRUE(m.drive(3).faults & fault::kTpdoLost);
  EXPECT_TRUE(m.drive(3).faults & fault::kHeartbeatLost);
  EXPECT_TRUE(m.drive(4).faults & fault::kTpdoLost);
  EXPECT_EQ(m.drive(4).last_emcy_code, kEmcyBusOffRecovered);  // back after the bus-off
  EXPECT_EQ(m.drive(0).faults, 0u);
  EXPECT_EQ(m.drive(5).faults, 0u);
  // The safety layer's reaction: quick stop for all; the healthy drives obey.
  MasterCommand qs;
  qs.command = DriveCommand::kQuickStop;
  for (int k = 0; k < 10; ++k) ml.cycle(qs);
  EXPECT_EQ(m.drive(0).state, DriveState::kQuickStopActive);
  EXPECT_EQ(m.drive(5).state, DriveState::kQuickStopActive);
  r.summary["master_after_quick_stop"] = master_json(ml);
  const json legs = r.finish();
  ASSERT_TRUE(legs.contains("legs")) << "no legs summary";
  EXPECT_EQ(legs["legs"][1]["state"], "fault");
}

TEST(HilCanopen, GarbageIsCountedAndChangesNothing) {
  BenchRun r("config/can/classical_2bus.yaml");
  MasterLoop ml(r);
  ASSERT_TRUE(ml.bring_up(20.0));
  MasterCommand hold;
  hold.command = DriveCommand::kEnable;
  hold.setpoint_m = ml.m().positions_m();
  for (int k = 0; k < 20; ++k) ml.cycle(hold);
  const MasterCounters before = ml.m().counters();
  const LegLengths pos = ml.m().positions_m();
  r.inject("0 garbage");
  r.inject("4 garbage");
  for (int k = 0; k < 40; ++k) ml.cycle(hold);
  const MasterCounters& after = ml.m().counters();
  r.summary["master"] = master_json(ml);
  r.finish();
  // Two bursts of 10 garbage frames; the 29-bit one and the spoofed SYNC/RPDO/NMT are
  // counted too. (The legs on the same bus do not hear each other's garbage here: one
  // process, and vcan does not loop a socket's frames back to itself.)
  EXPECT_EQ(after.rx_bad_length - before.rx_bad_length, 8u);
  EXPECT_EQ(after.rx_spoofed - before.rx_spoofed, 6u);
  EXPECT_EQ(after.rx_unknown_id - before.rx_unknown_id, 6u);
  EXPECT_EQ(ml.m().faults(), 0u);
  EXPECT_TRUE(ml.m().all_enabled());
  for (std::size_t i = 0; i < kLegCount; ++i)
    EXPECT_NEAR(ml.m().positions_m()[i], pos[i], 2e-5);
  EXPECT_FALSE(r.dbc_ok) << "the garbage frames should not decode with the DBC";
}

TEST(HilCanopen, MasterKilledMidMotionLegsQuickStop) {
  BenchRun r("config/can/fd_1m5m.yaml");
  // Natively 0.2 m/s; inside user-mode-linux the drives' watchdog is 10 stretched cycles
  // (1 s): the legs move slower there.
  const double v_move = in_uml() ? 0.06 : 0.2;
  const pid_t master = fork();
  if (master == 0) {
    // The controller: bring up, then move all legs up at v_move until killed.
    MasterLoop ml(r);
    if (!ml.bring_up(20.0)) _exit(3);
    const LegLengths base = ml.m().positions_m();
    for (int k = 0;; ++k) {
      MasterCommand c;
      c.command = DriveCommand::kEnable;
      c.setpoint_m = base;
      for (auto& x : c.setpoint_m) x += std::min(v_move * k * to_seconds(r.period), 0.22);
      ml.cycle(c);
    }
  }
  // Wait for the legs to move (bring-up + ~0.5 s), watching from a socket of our own.
  auto probe = can::CanSocket::open("vcan0");
  std::array<can::Frame, 64> rx{};
  bool moving = false, have_p0 = false;
  std::int32_t p0 = 0, last_seen = 0;
  const time_ns end = mono_now() + 25 * kNsPerS;
  while (mono_now() < end && !moving) {
    const int n = probe->receive_wait(rx.data(), 64, 100 * kNsPerMs);
    for (int i = 0; i < n; ++i) {
      const auto& f = rx[static_cast<std::size_t>(i)];
      // Leg 0's TPDO (FD, 6 bytes) in Operation Enabled: kill once it has moved 20 mm.
      if (f.id == 0x181 && f.len == 6 && (get_u16(&f.data[0]) & 0x6F) == 0x27) {
        const std::int32_t p = get_i32(&f.data[2]);
        if (!have_p0) {
          p0 = p;
          have_p0 = true;
        }
        last_seen = p;
        if (p - p0 > 20'000) moving = true;
      }
    }
  }
  ASSERT_TRUE(moving) << "the legs never moved";
  kill(master, SIGKILL);
  int st = 0;
  waitpid(master, &st, 0);
  r.summary["killed"] = "SIGKILL mid-motion";
  usleep(1'500'000);  // watchdog + deceleration, with a wide margin for UML
  const json legs = r.finish();
  ASSERT_TRUE(legs.contains("legs")) << "no legs summary";
  for (std::size_t i = 0; i < kLegCount; ++i) {
    const json& g = legs["legs"][i];
    SCOPED_TRACE("leg " + std::to_string(i));
    EXPECT_EQ(g["state"], "quick_stop_active");
    EXPECT_EQ(g["velocity_m_s"].get<double>(), 0.0);
    ASSERT_TRUE(g.contains("self_stop"));
    const json& s = g["self_stop"];
    const double v0 = std::abs(s["velocity_at_trip_m_s"].get<double>());
    const double a = g["quick_stop_decel_m_s2"].get<double>();
    // (In CSP the drive first holds the last target it got, so it may already be slow when
    // its watchdog trips; the bound below covers both.)
    EXPECT_GE(s["standstill_after_s"].get<double>(), 0.0);
    EXPECT_LE(s["max_decel_m_s2"].get<double>(), a + 1e-9);  // within the drive's limit
    EXPECT_LE(std::abs(s["travel_after_trip_m"].get<double>()), v0 * v0 / (2 * a) + 1e-3);
    if (i == 0) {
      // From the last position the observer saw before the kill to where the leg stopped:
      // at most two cycles of motion plus a full-speed quick stop, plus 2 mm.
      const double seen = static_cast<double>(last_seen) * kPositionUnit_m;
      const double bound = v_move * 2 * to_seconds(r.period) + v_move * v_move / (2 * a) + 0.002;
      EXPECT_LE(std::abs(g["length_m"].get<double>() - seen), bound);
    }
    EXPECT_TRUE(g["last_emcy"] == kEmcySyncLost || g["last_emcy"] == kEmcyHeartbeat);
  }
}

TEST(HilCanopen, BusLoadAgreesWithCanbusload) {
  BenchRun r("config/can/classical_2bus.yaml");
  MasterLoop ml(r);
  ASSERT_TRUE(ml.bring_up(20.0));
  MasterCommand hold;
  hold.command = DriveCommand::kEnable;
  hold.setpoint_m = ml.m().positions_m();
  for (int k = 0; k < 20; ++k) ml.cycle(hold);
  const std::string out = r.dir + "/canbusload.txt";
  const pid_t cbl = spawn_sh("exec stdbuf -oL canbusload vcan0@1000000 vcan1@1000000 > " + out);
  const time_ns t0 = mono_now();
  timespec rt{};
  clock_gettime(CLOCK_REALTIME, &rt);
  const double real_start = static_cast<double>(rt.tv_sec) + 1e-9 * static_cast<double>(rt.tv_nsec);
  const std::uint64_t c0 = ml.cycles;
  while (mono_now() - t0 < 8 * kNsPerS) ml.cycle(hold);
  const double secs = to_seconds(mono_now() - t0);
  const double cycles_per_s = static_cast<double>(ml.cycles - c0) / secs;
  stop_child(cbl, SIGINT);
  r.summary["master"] = master_json(ml);
  // canbusload prints one line per interface per second: "vcan0@1000000 frames bits payload N%".
  std::ifstream f(out);
  double cbl_frames = 0, cbl_bits = 0;
  int windows = 0;
  for (std::string line; std::getline(f, line);) {
    std::stringstream ss(line);
    std::string name;
    double frames = 0, bits = 0;
    ss >> name >> frames >> bits;
    if (name == "vcan0@1000000" && frames > 0) {
      cbl_frames += frames;
      cbl_bits += bits;
      ++windows;
    }
  }
  r.finish();
  ASSERT_GE(windows, 1) << "canbusload printed nothing usable (" << out << ")";
  // The same traffic counted with the calculator's per-frame bits (kernel length.h), from the
  // recorded log: every vcan0 frame after bring-up.
  std::ifstream log(r.dir + "/candump.log");
  double log_frames = 0, log_bits = 0;
  for (std::string line; std::getline(log, line);) {
    char iface[16] = {}, rest[256] = {};
    double ts = 0;
    if (std::sscanf(line.c_str(), "(%lf) %15s %255s", &ts, iface, rest) != 3) continue;
    if (std::string(iface) != "vcan0" || ts < real_start) continue;  // steady state only
    can::Frame fr;
    if (!can::parse_frame(rest, fr)) continue;
    log_frames += 1;
    log_bits += kernel_frame_bits(fr.fd, true, fr.len);
  }
  const time_ns actual_period = static_cast<time_ns>(1e9 / cycles_per_s);
  const auto predicted = compute_load(r.layout, actual_period);
  r.summary["canbusload"] = {{"windows", windows}, {"frames", cbl_frames}, {"bits", cbl_bits},
                             {"bits_per_frame", cbl_bits / cbl_frames},
                             {"bits_per_s", cbl_bits / windows}};
  r.summary["log"] = {{"frames", log_frames}, {"bits_per_frame", log_bits / log_frames}};
  r.summary["calculator"] = {{"cycles_per_s", cycles_per_s},
                             {"bits_per_s_at_measured_rate", predicted[0].canbusload_bits_per_s},
                             {"percent_at_layout_period",
                              compute_load(load_layout("config/can/classical_2bus.yaml"),
                                           2 * kNsPerMs)[0].average_percent}};
  std::ofstream(r.dir + "/summary.json") << r.summary.dump(2) << "\n";
  // 1) Bit-count conventions: canbusload's 55 + 10n and the kernel's formula agree frame by
  //    frame, so the bits per frame of the same traffic must agree closely (the log covers a
  //    little more than canbusload's windows: the mix of SYNC/PDO/heartbeat differs slightly).
  EXPECT_NEAR(cbl_bits / cbl_frames, log_bits / log_frames, 0.01 * log_bits / log_frames)
      << r.summary.dump(2);
  // 2) Load: canbusload's bits per second against the calculator at the measured cycle rate.
  //    Natively the cycle holds its period (5 %); inside user-mode-linux on a loaded machine the
  //    cycle rate wanders within canbusload's windows (15 %).
  const double tol = in_uml() ? 0.15 : 0.05;
  EXPECT_NEAR(cbl_bits / windows, predicted[0].canbusload_bits_per_s,
              tol * predicted[0].canbusload_bits_per_s) << r.summary.dump(2);
}
