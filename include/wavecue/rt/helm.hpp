#pragma once
// Helm input: throttle and rudder from a scenario file (scripted helm), a Linux joystick or
// gamepad (evdev), or CAN frames of an instrumented helm. Whatever the source, it ends as a
// HelmSample written into a seqlock that the physics thread reads at the start of each step.
//
// Scenario file (config/rt/helm/*.yaml):
//   helm_scenario:
//     points:                  # [t_s, throttle (-1..1), rudder_deg (+ = to starboard)]
//       - [0.0, 0.0, 0.0]
//       - [2.0, 1.0, 0.0]
//     interpolation: linear    # linear | step
//   Before the first point the first values hold, after the last the last ones.
//
// CAN helm frame (proposed for the DBC in config/can/, id from config helm.can_id, default
// 0x1A0: below every CANopen PDO id of nodes 1..6 only in priority terms it sits between
// TPDO1 0x181..0x186 and RPDO1 0x201..0x206, so it never delays SYNC or a setpoint):
//   classical, DLC 6, little-endian:
//     bytes 0-1  int16 throttle, 1e-4 per bit, -10000..10000 (-1..1)
//     bytes 2-3  int16 rudder, 0.01 deg per bit, +-6000 (+-60 deg), + = to starboard
//     byte  4    uint8 rolling counter (+1 per frame, wraps)
//     byte  5    uint8 flags: bit0 = helm valid (0: sensor fault, frame ignored)
//   Anything else (wrong DLC, FD, out-of-range value, invalid flag) is refused and counted.
//
// evdev: EV_ABS events of two axes (config: ABS codes), scaled by the axis range from
// EVIOCGABS to -1..1; throttle optionally inverted (stick forward is negative on most pads).

#include <array>
#include <atomic>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

#include "wavecue/core/conventions.hpp"
#include "wavecue/core/piecewise_linear.hpp"
#include "wavecue/rt/seqlock.hpp"

namespace wavecue::rt {

struct HelmSample {
  double throttle = 0.0;     // -1..1
  double rudder_rad = 0.0;   // + turns to starboard
  std::uint64_t seq = 0;     // +1 per new input
  time_ns input_ns = 0;      // CLOCK_MONOTONIC when the input arrived (0: scripted)
  std::uint8_t source = 0;   // HelmSource
};
using HelmSeqlock = Seqlock<HelmSample>;

/// Scripted helm: throttle and rudder as functions of sim time. Evaluation is noexcept and
/// allocation-free (in the physics thread).
class ScenarioHelm {
 public:
  ScenarioHelm() = default;
  /// Throws config::ConfigError naming the file and key.
  static ScenarioHelm load_file(const std::string& path);
  static ScenarioHelm load_string(const std::string& yaml, const std::string& name);

  /// throttle in [-1, 1], rudder in rad at sim time t.
  void at(time_ns t, double& throttle, double& rudder_rad) const noexcept;
  double duration_s() const noexcept { return t_.empty() ? 0.0 : t_.back(); }
  std::size_t size() const noexcept { return t_.size(); }

 private:
  std::vector<double> t_, thr_, rud_;
  bool step_ = false;
};

// ---- CAN helm frame ----
struct CanHelmValue {
  double throttle = 0;
  double rudder_rad = 0;
  std::uint8_t counter = 0;
};
/// Decodes a helm frame payload. False (value untouched) if it must be refused.
bool decode_can_helm(bool fd, std::uint8_t len, const std::uint8_t* data, CanHelmValue& out) noexcept;
/// Encodes (for the bench's helm emulator and tests): 6 bytes into data.
void encode_can_helm(double throttle, double rudder_rad, std::uint8_t counter, std::uint8_t* data) noexcept;

// ---- evdev ----
struct AxisRange {
  int min = -32768, max = 32767;
};
/// Maps a raw axis value to -1..1 (clamped); `invert` flips the sign.
double scale_axis(int value, const AxisRange& r, bool invert) noexcept;

/// Reads a gamepad in a non-RT thread and writes HelmSamples. open() throws with a clear
/// message if the device is absent, unreadable or has not the configured axes.
class EvdevHelm {
 public:
  struct Options {
    std::string device;
    int throttle_axis = 1, rudder_axis = 0;
    bool invert_throttle = true;
    double max_rudder_rad = deg_to_rad(30.0);
    int cpu = -1;
  };
  EvdevHelm() = default;
  ~EvdevHelm() { stop(); }
  EvdevHelm(const EvdevHelm&) = delete;
  EvdevHelm& operator=(const EvdevHelm&) = delete;
  void start(const Options& opt, HelmSeqlock& out);
  void stop() noexcept;
  std::uint64_t events() const noexcept { return events_.load(); }

 private:
  void run() noexcept;
  Options opt_;
  HelmSeqlock* out_ = nullptr;
  int fd_ = -1;
  AxisRange thr_range_, rud_range_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> events_{0};
  std::thread thread_;
};

}  // namespace wavecue::rt
