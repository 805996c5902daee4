// `wavecue maneuver NAME [--config FILE] [--sea FILE] [--out DIR] [--no-plot]`: runs one
// manoeuvre of the boat model faster than real time (maneuver.hpp), writes DIR/NAME.csv and
// the plots DIR/NAME_*.png (scripts/plot_maneuver.py, matplotlib), prints one JSON line.
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "wavecue/physics/boat.hpp"
#include "wavecue/physics/maneuver.hpp"
#include "wavecue/physics/sea.hpp"

namespace wavecue::app {
namespace {

struct ManeuverArgs {
  std::string name, config, sea, out = "maneuver-out";
  bool no_plot = false;
};

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += (c == '\'') ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

void run(const ManeuverArgs& a) {
  namespace fs = std::filesystem;
  const std::string src = physics::source_dir();
  const std::string cfg_path = a.config.empty() ? src + "/config/boat/brio620.yaml" : a.config;
  physics::BoatConfig cfg = physics::load_boat_file(cfg_path);
  std::shared_ptr<physics::Sea> sea =
      a.sea.empty() ? std::make_shared<physics::FlatSea>() : physics::load_sea_file(a.sea);
  physics::BoatModel boat(std::move(cfg), *sea);
  const auto t0 = std::chrono::steady_clock::now();
  const physics::ManeuverResult r = physics::run_maneuver(a.name, boat);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  fs::create_directories(a.out);
  const std::string csv = (fs::path(a.out) / (a.name + ".csv")).string();
  physics::write_maneuver_csv(r, csv);

  nlohmann::json j;
  j["maneuver"] = r.name;
  for (const auto& [k, v] : r.figures) j[k] = std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
  j["completed"] = r.completed;
  if (!r.note.empty()) j["note"] = r.note;
  j["cubes"] = boat.config().hull.size();
  j["sim_time_s"] = r.samples.empty() ? 0.0 : r.samples.back().t_s;
  j["steps"] = boat.steps();
  j["wall_time_s"] = wall;
  j["csv"] = csv;

  if (!a.no_plot) {
    const std::string script = src + "/scripts/plot_maneuver.py";
    if (!fs::exists(script)) throw std::runtime_error("plot script not found: " + script);
    // The first python3 that has matplotlib (PATH may hold one without it, e.g. pyenv).
    std::string py;
    for (const char* cand : {"python3", "/usr/bin/python3"}) {
      const std::string probe = std::string(cand) + " -c 'import matplotlib' >/dev/null 2>&1";
      if (std::system(probe.c_str()) == 0) {
        py = cand;
        break;
      }
    }
    if (py.empty())
      throw std::runtime_error(
          "plots need python3 with matplotlib (Debian: apt-get install python3-matplotlib); "
          "the CSV is in " + csv + "; use --no-plot to skip the plots");
    const std::string cmd = py + " " + shell_quote(script) + " " + shell_quote(csv) + " " +
                            shell_quote(a.name) + " >/dev/null";
    if (std::system(cmd.c_str()) != 0) throw std::runtime_error("plotting failed: " + cmd);
    j["plots"] = (fs::path(a.out) / (a.name + "_*.png")).string();
  }
  std::cout << j.dump() << std::endl;
}

}  // namespace

void add_physics_commands(CLI::App& app) {
  static ManeuverArgs args;
  std::string names;
  for (const auto& n : physics::maneuver_names()) names += (names.empty() ? "" : ", ") + n;
  auto* cmd = app.add_subcommand("maneuver", "Run a boat manoeuvre faster than real time (" +
                                                 names + ")");
  cmd->add_option("name", args.name, "manoeuvre: " + names)->required();
  cmd->add_option("--config", args.config, "boat YAML (default config/boat/brio620.yaml)");
  cmd->add_option("--sea", args.sea, "sea YAML (default: flat calm)");
  cmd->add_option("--out", args.out, "output directory for the CSV and plots");
  cmd->add_flag("--no-plot", args.no_plot, "write the CSV only");
  cmd->callback([] { run(args); });
}

}  // namespace wavecue::app
