#pragma once
// Hostile input generator shared by the property test and the certification battery's
// "random" scenarios: cues that are noise, NaN/inf bursts, huge steps, bang-bang, fast sines,
// stale periods; random operator commands; feedback dropouts, drive faults, overrun bursts,
// late and early clocks. Deterministic for a seed.
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

#include "wavecue/safety/safety_layer.hpp"

namespace wavecue::certify {
using namespace wavecue::safety;

class Hostile {
 public:
  explicit Hostile(std::uint64_t seed) : rng_(seed) {}

  /// Fills the cue part of `in` and says whether to bump the sequence number.
  bool cue(SafetyInput& in, std::int64_t k) {
    if (--left_ <= 0) {
      mode_ = pick(9);
      left_ = 1 + pick(600);
      if (mode_ == 5) left_ = 1 + pick(40);  // stale: mostly short, sometimes a stale fault
      for (auto& a : amp_) a = uni() * 3.0;
      freq_ = 0.05 + 30.0 * uni() * uni();
    }
    double c[6] = {};
    const double scale[6] = {0.085, 0.085, 0.085, 0.44, 0.44, 0.52};
    switch (mode_) {
      case 0:  // white noise up to 3x the box
        for (int i = 0; i < 6; ++i) c[i] = sym() * 3.0 * scale[i];
        break;
      case 1:  // bang-bang between huge values
        if (k % (1 + static_cast<int>(amp_[0] * 100)) == 0) sign_ = -sign_;
        for (int i = 0; i < 6; ++i) c[i] = sign_ * 1e6;
        break;
      case 2:  // sines, every axis, up to 3x the box
        for (int i = 0; i < 6; ++i) c[i] = amp_[i] * scale[i] * std::sin(freq_ * 0.006283 * static_cast<double>(k) + i);
        break;
      case 3:  // NaN / inf bursts mixed with values
        for (int i = 0; i < 6; ++i) {
          const int r = pick(4);
          c[i] = r == 0 ? std::nan("") : r == 1 ? std::numeric_limits<double>::infinity()
                                                 : r == 2 ? -1e308 : sym() * scale[i];
        }
        break;
      case 4:  // held steps
        if (pick(100) == 0)
          for (int i = 0; i < 6; ++i) held_[i] = sym() * 2.0 * scale[i];
        for (int i = 0; i < 6; ++i) c[i] = held_[i];
        break;
      case 5:  // stale: nothing new
        for (int i = 0; i < 6; ++i) c[i] = held_[i];
        write(in, c);
        return false;
      case 6:  // corner chasing: all axes at their extremes with flipping signs
        for (int i = 0; i < 6; ++i) c[i] = (pick(2) ? 1 : -1) * scale[i];
        break;
      case 7:  // random walk with big increments
        for (int i = 0; i < 6; ++i) {
          walk_[i] += sym() * 0.02 * scale[i];
          c[i] = walk_[i];
        }
        break;
      default:  // sequence number jumps, cue denormals / tiny values
        for (int i = 0; i < 6; ++i) c[i] = sym() * 1e-300;
        in.cue_seq += static_cast<std::uint64_t>(pick(1000));
        break;
    }
    write(in, c);
    return true;
  }

  /// Random operator command (or none = -1).
  int command() {
    const int r = pick(100000);
    if (r < 400) return static_cast<int>(OperatorCommand::kEngage);
    if (r < 405) return static_cast<int>(OperatorCommand::kPark);
    if (r < 407) return static_cast<int>(OperatorCommand::kEstop);
    if (r < 900) return static_cast<int>(OperatorCommand::kReset);
    return -1;
  }

  std::uint32_t pick(std::uint32_t n) { return static_cast<std::uint32_t>(rng_() % n); }
  double uni() { return std::uniform_real_distribution<double>(0.0, 1.0)(rng_); }
  double sym() { return std::uniform_real_distribution<double>(-1.0, 1.0)(rng_); }

 private:
  static void write(SafetyInput& in, const double* c) {
    in.cue = PlatformPose{c[0], c[1], c[2], c[3], c[4], c[5]};
  }
  std::mt19937_64 rng_;
  int mode_ = 0, left_ = 0;
  double amp_[6] = {}, held_[6] = {}, walk_[6] = {};
  double freq_ = 1, sign_ = 1;
};

}  // namespace wavecue::certify
