// `wavecue drives` (the emulated legs on SocketCAN) and `wavecue busload` (the bus budget).
#include <cstdio>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "wavecue/canopen/layout.hpp"
#include "wavecue/config/node.hpp"
#include "wavecue/drives/bench.hpp"

namespace wavecue::app {

namespace {

std::vector<std::string> split_commas(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string p; std::getline(ss, p, ',');)
    if (!p.empty()) out.push_back(p);
  return out;
}

/// Layout figures as JSON; the layout file is parsed WITHOUT the ceiling check so a refused
/// layout still shows its table (the refusal is reported beside it).
nlohmann::json busload_json(const std::string& path) {
  nlohmann::json j;
  j["file"] = path;
  canopen::Layout l;
  try {
    l = canopen::load_layout(path);
    j["accepted"] = true;
  } catch (const config::ConfigError& e) {
    j["accepted"] = false;
    j["refusal"] = e.what();
    // Figures anyway: re-read with the ceiling lifted (a malformed file fails here again).
    std::stringstream text;
    text << std::ifstream(path).rdbuf();
    std::string t = text.str();
    t += "\n";
    try {
      l = canopen::load_layout_text(
          t.find("ceiling_percent") == std::string::npos ? t + "ceiling_percent: 100\n" : t, path);
    } catch (const config::ConfigError&) {
      return j;
    }
  }
  j["name"] = l.name;
  j["cycle_period_us"] = l.cycle_period_ns / kNsPerUs;
  j["ceiling_percent"] = l.ceiling_percent;
  for (const auto& b : canopen::compute_load(l, l.cycle_period_ns)) {
    nlohmann::json jb;
    jb["bus"] = b.bus;
    jb["worst_case_percent"] = b.average_percent;
    jb["no_stuffing_percent"] = b.average_percent_nostuff;
    jb["cycle_time_us"] = b.cycle_time_us;
    jb["peak_cycle_percent"] = b.peak_cycle_percent;
    if (b.canbusload_can_measure) jb["canbusload_bits_per_s"] = b.canbusload_bits_per_s;
    else jb["canbusload_bits_per_s"] = nullptr;  // canbusload 2020.11 cannot see FD frames
    for (const auto& e : b.entries)
      jb["frames"].push_back({{"what", e.what}, {"len", e.len}, {"fd", e.fd}, {"brs", e.brs},
                              {"per_s", e.frames_per_s}, {"bits_nominal", e.bits.nominal},
                              {"bits_data", e.bits.data}, {"time_us", e.time_us},
                              {"percent", e.percent}});
    j["buses"].push_back(jb);
  }
  return j;
}

}  // namespace

void add_can_commands(CLI::App& app) {
  // ---- busload
  auto* bl = app.add_subcommand("busload", "worst-case CAN bus load of the layouts (config/can)");
  auto files = std::make_shared<std::vector<std::string>>();
  bl->add_option("--config", *files, "layout file(s); default: every config/can/*.yaml layout");
  bl->callback([files] {
    std::vector<std::string> paths = *files;
    if (paths.empty()) {
      for (const auto& e : std::filesystem::directory_iterator("config/can"))
        if (e.path().extension() == ".yaml" && e.path().filename() != "legs.yaml")
          paths.push_back(e.path().string());
      std::sort(paths.begin(), paths.end());
      if (paths.empty()) throw std::runtime_error("busload: no layouts in config/can/");
    }
    nlohmann::json out = nlohmann::json::array();
    bool all_ok = true;
    for (const auto& p : paths) {
      out.push_back(busload_json(p));
      all_ok = all_ok && out.back().value("accepted", false);
    }
    std::printf("%s\n", out.dump(2).c_str());
    if (!all_ok) throw config::ConfigError("busload: a layout is refused (see \"refusal\" above)");
  });

  // ---- drives
  auto* dr = app.add_subcommand("drives", "emulate the six CiA 402 legs on SocketCAN (vcan)");
  struct Opts {
    std::string can, config = "config/can/classical_2bus.yaml", legs = "config/can/legs.yaml";
    std::vector<std::string> inject;
    int period_us = 0;
    double watchdog_cycles = 20;
    int rt_priority = 0;
    double duration_s = 0;
    std::string summary, control;
  };
  auto o = std::make_shared<Opts>();
  dr->add_option("--can", o->can, "interface(s), one per layout bus: vcan0[,vcan1]")->required();
  dr->add_option("--config", o->config, "bus layout (config/can/*.yaml)");
  dr->add_option("--legs", o->legs, "leg model and fault schedule (config/can/legs.yaml)");
  dr->add_option("--inject", o->inject, "T_MS:LEG:KIND[:PARAM[:DURATION_MS]] (repeatable)");
  dr->add_option("--period-us", o->period_us, "the master's actual (stretched) cycle, us");
  dr->add_option("--watchdog-cycles", o->watchdog_cycles,
                 "with --period-us: watchdog = max(watchdog_ms, N periods) (default 20)");
  dr->add_option("--rt-priority", o->rt_priority,
                 "SCHED_FIFO priority of the legs (0 = normal; above the master's)");
  dr->add_option("--duration-s", o->duration_s, "stop after this long (default: on SIGTERM)");
  dr->add_option("--summary", o->summary, "write the JSON summary here (default stdout)");
  dr->add_option("--control", o->control, "UNIX datagram socket for 'LEG KIND [PARAM [MS]]'");
  dr->callback([o] {
    drives::DrivesOptions d;
    d.layout = canopen::load_layout(o->config);
    d.ifaces = split_commas(o->can);
    if (d.ifaces.size() != d.layout.buses.size())
      throw config::ConfigError("drives: --can names " + std::to_string(d.ifaces.size()) +
                                " interface(s) but layout " + o->config + " has " +
                                std::to_string(d.layout.buses.size()) + " bus(es)");
    d.legs = drives::load_legs_config(o->legs);
    for (const auto& s : o->inject) d.legs.inject.push_back(drives::parse_injection(s));
    if (o->period_us < 0 || o->period_us > 1'000'000)
      throw config::ConfigError("drives: --period-us must be 0..1000000");
    d.period_override_ns = static_cast<time_ns>(o->period_us) * kNsPerUs;
    if (o->watchdog_cycles < 1 || o->watchdog_cycles > 1000)
      throw config::ConfigError("drives: --watchdog-cycles must be 1..1000");
    if (o->rt_priority < 0 || o->rt_priority > 99)
      throw config::ConfigError("drives: --rt-priority must be 0..99");
    d.watchdog_cycles = o->watchdog_cycles;
    d.rt_priority = o->rt_priority;
    d.duration_s = o->duration_s;
    d.summary_path = o->summary;
    d.control_path = o->control;
    drives::run_drives(d);
  });
}

}  // namespace wavecue::app
