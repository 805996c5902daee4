// `wavecue washout --in FILE.csv --out FILE.csv [--config FILE]`: the classical washout offline.
// `wavecue cue-eval [--config FILE] [--manoeuvre NAME]... [--trace-dir DIR]`: vestibular
// evaluation of the tuning on the synthetic manoeuvres (docs/cueing.md).
#include <cmath>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "wavecue/cueing/config.hpp"
#include "wavecue/cueing/csv.hpp"
#include "wavecue/cueing/evaluate.hpp"
#include "wavecue/cueing/manoeuvres.hpp"
#include "wavecue/cueing/washout.hpp"

namespace wavecue::app {

namespace {

constexpr const char* kDefaultCueingConfig = "config/cueing/default.yaml";

nlohmann::json axis_json(const cueing::AxisMetrics& m, double unit) {
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  return {{"rms_error", m.rms_error * unit}, {"correlation", num(m.correlation)},
          {"boat_rms", m.boat_rms * unit},   {"platform_rms", m.platform_rms * unit},
          {"false_cues", m.false_cues},      {"false_cue_s", m.false_cue_s}};
}

void write_trace(const std::string& path, const std::vector<cueing::TraceRow>& rows) {
  std::ofstream o(path);
  if (!o) throw std::runtime_error("cannot write " + path);
  o << "t_s,fx_boat,fy_boat,fz_boat,wx_boat,wy_boat,wz_boat,fx_pf,fy_pf,fz_pf,wx_pf,wy_pf,wz_pf,"
       "pfx_boat,pfy_boat,pfz_boat,pwx_boat,pwy_boat,pwz_boat,pfx_pf,pfy_pf,pfz_pf,pwx_pf,pwy_pf,"
       "pwz_pf,x_m,y_m,z_m,roll_rad,pitch_rad,yaw_rad,tilt_roll_rad,tilt_pitch_rad\n";
  o.precision(9);
  for (std::size_t i = 0; i < rows.size(); i += 10) {  // 100 Hz is plenty for plots
    const auto& r = rows[i];
    o << r.t_s;
    for (const auto* a : {&r.f_boat, &r.w_boat, &r.f_pf, &r.w_pf, &r.pf_boat, &r.pw_boat, &r.pf_pf,
                          &r.pw_pf})
      for (double v : *a) o << ',' << v;
    for (double v : r.pose) o << ',' << v;
    o << ',' << r.tilt[0] << ',' << r.tilt[1] << '\n';
  }
}

}  // namespace

void add_cueing_commands(CLI::App& app) {
  {
    auto* cmd = app.add_subcommand(
        "washout", "Run the classical washout offline on a CSV of t_s,fx,fy,fz,wx,wy,wz");
    static std::string in_path, out_path, cfg_path = kDefaultCueingConfig;
    static bool internals = false;
    cmd->add_option("--in", in_path, "input CSV (t_s, fx, fy, fz m/s^2 in H FRD, wx, wy, wz rad/s)")
        ->required();
    cmd->add_option("--out", out_path, "output CSV (t_s, x_m, y_m, z_m, roll/pitch/yaw_deg)")
        ->required();
    cmd->add_option("--config", cfg_path, "cueing YAML")->capture_default_str();
    cmd->add_flag("--internals", internals, "also write the channel internals");
    cmd->callback([] {
      auto cfg = cueing::load_cueing_file(cfg_path);
      std::ifstream in(in_path);
      if (!in) throw std::runtime_error("cannot open " + in_path);
      const auto csv = cueing::read_cue_csv(in, in_path);
      cfg.washout.sample_period_s = csv.sample_period_s;  // the file's own fixed step
      cueing::ClassicalWashout wo(cfg);
      std::ofstream out(out_path);
      if (!out) throw std::runtime_error("cannot write " + out_path);
      out << "t_s,x_m,y_m,z_m,roll_deg,pitch_deg,yaw_deg";
      if (internals)
        out << ",tilt_roll_deg,tilt_pitch_deg,hp_roll_deg,hp_pitch_deg,hp_yaw_deg,a_hp_x,a_hp_y,"
               "a_hp_z,f_pf_x,f_pf_y,f_pf_z,w_pf_x,w_pf_y,w_pf_z,status";
      out << '\n';
      out.precision(9);
      std::array<double, 6> peak{};
      std::uint64_t beyond = 0;
      for (const auto& c : csv.cues) {
        const auto p = wo.step(c);
        const auto& n = wo.internals();
        out << to_seconds(c.t) << ',' << p.x_m << ',' << p.y_m << ',' << p.z_m << ','
            << rad_to_deg(p.roll_rad) << ',' << rad_to_deg(p.pitch_rad) << ','
            << rad_to_deg(p.yaw_rad);
        if (internals) {
          out << ',' << rad_to_deg(n.tilt_rad[0]) << ',' << rad_to_deg(n.tilt_rad[1]);
          for (double v : n.angle_hp_rad) out << ',' << rad_to_deg(v);
          for (double v : n.a_hp_F) out << ',' << v;
          for (double v : n.f_P_P) out << ',' << v;
          for (double v : n.w_FP_P) out << ',' << v;
          out << ',' << wo.status();
        }
        out << '\n';
        const auto a = p.as_array();
        for (std::size_t i = 0; i < 6; ++i) peak[i] = std::max(peak[i], std::fabs(a[i]));
        if (wo.status() & cueing::kPoseBeyondLimits) ++beyond;
      }
      if (!out) throw std::runtime_error("error writing " + out_path);
      nlohmann::json j{{"in", in_path},
                       {"out", out_path},
                       {"rows", csv.cues.size()},
                       {"sample_period_s", csv.sample_period_s},
                       {"peak_m", {peak[0], peak[1], peak[2]}},
                       {"peak_deg", {rad_to_deg(peak[3]), rad_to_deg(peak[4]), rad_to_deg(peak[5])}},
                       {"steps_beyond_limits", beyond}};
      std::cout << j.dump() << '\n';
    });
  }
  {
    auto* cmd = app.add_subcommand(
        "cue-eval", "Evaluate the washout tuning with a vestibular model on synthetic manoeuvres");
    static std::string cfg_path = kDefaultCueingConfig, trace_dir;
    static std::vector<std::string> names;
    cmd->add_option("--config", cfg_path, "cueing YAML")->capture_default_str();
    cmd->add_option("--manoeuvre", names,
                    "rest, surge_step, acceleration, braking, turn, waves (default: all)");
    cmd->add_option("--trace-dir", trace_dir, "write <dir>/cueing_<name>.csv traces for plots");
    cmd->callback([] {
      const auto cfg = cueing::load_cueing_file(cfg_path);
      const auto list = names.empty() ? cueing::manoeuvre_names() : names;
      nlohmann::json all = nlohmann::json::array();
      for (const auto& n : list) {
        const auto m = cueing::make_manoeuvre(n, cfg.washout.sample_period_s);
        std::vector<cueing::TraceRow> trace;
        const auto ev = cueing::evaluate(cfg, n, m.cues, trace_dir.empty() ? nullptr : &trace);
        if (!trace_dir.empty()) write_trace(trace_dir + "/cueing_" + n + ".csv", trace);
        nlohmann::json jf = nlohmann::json::array(), jw = nlohmann::json::array();
        for (std::size_t i = 0; i < 3; ++i) {
          jf.push_back(axis_json(ev.specific_force[i], 1.0));
          jw.push_back(axis_json(ev.angular_rate[i], rad_to_deg(1.0)));
        }
        all.push_back({{"manoeuvre", n},
                       {"description", m.description},
                       {"steps", ev.steps},
                       {"specific_force_m_s2", jf},
                       {"angular_rate_deg_s", jw},
                       {"peak_m", {ev.peak_abs[0], ev.peak_abs[1], ev.peak_abs[2]}},
                       {"peak_deg",
                        {rad_to_deg(ev.peak_abs[3]), rad_to_deg(ev.peak_abs[4]),
                         rad_to_deg(ev.peak_abs[5])}},
                       {"steps_beyond_limits", ev.steps_beyond_limits},
                       {"max_tilt_rate_deg_s", rad_to_deg(ev.max_tilt_rate_rad_s)}});
      }
      std::cout << nlohmann::json{{"config", cfg_path}, {"manoeuvres", all}}.dump(1) << '\n';
    });
  }
}

}  // namespace wavecue::app
