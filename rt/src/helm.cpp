#include "wavecue/rt/helm.hpp"

#include <fcntl.h>
#include <linux/input.h>
#include <poll.h>
#include <pthread.h>
#include <sched.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "wavecue/config/node.hpp"
#include "wavecue/rt/config.hpp"

namespace wavecue::rt {

namespace {
ScenarioHelm parse(const config::Node& root, ScenarioHelm h, std::vector<double>& t,
                   std::vector<double>& thr, std::vector<double>& rud, bool& step) {
  const auto s = root.child("helm_scenario");
  step = s.choice_or("interpolation", "linear", {"linear", "step"}) == "step";
  const auto items = s.items("points", 1, 100000);
  for (const auto& it : items) {
    const double ti = it.number("t_s", 0.0, 1e6);
    if (!t.empty() && ti <= t.back()) it.fail("t_s", "times must be strictly increasing");
    t.push_back(ti);
    thr.push_back(it.number("throttle", -1.0, 1.0));
    rud.push_back(deg_to_rad(it.number("rudder_deg", -60.0, 60.0)));
  }
  root.finish();
  return h;
}
}  // namespace

ScenarioHelm ScenarioHelm::load_string(const std::string& yaml, const std::string& name) {
  ScenarioHelm h;
  parse(config::Node::load_string(yaml, name), {}, h.t_, h.thr_, h.rud_, h.step_);
  return h;
}
ScenarioHelm ScenarioHelm::load_file(const std::string& path) {
  ScenarioHelm h;
  parse(config::Node::load_file(path), {}, h.t_, h.thr_, h.rud_, h.step_);
  return h;
}

void ScenarioHelm::at(time_ns t, double& throttle, double& rudder_rad) const noexcept {
  if (t_.empty()) {
    throttle = 0;
    rudder_rad = 0;
    return;
  }
  const double ts = to_seconds(t);
  if (ts <= t_.front()) {
    throttle = thr_.front();
    rudder_rad = rud_.front();
    return;
  }
  if (ts >= t_.back()) {
    throttle = thr_.back();
    rudder_rad = rud_.back();
    return;
  }
  // Binary search: bounded by log2(100000) < 17 steps.
  const auto it = std::upper_bound(t_.begin(), t_.end(), ts);
  const auto k = static_cast<std::size_t>(it - t_.begin()) - 1;
  if (step_) {
    throttle = thr_[k];
    rudder_rad = rud_[k];
    return;
  }
  const double a = (ts - t_[k]) / (t_[k + 1] - t_[k]);
  throttle = thr_[k] + a * (thr_[k + 1] - thr_[k]);
  rudder_rad = rud_[k] + a * (rud_[k + 1] - rud_[k]);
}

bool decode_can_helm(bool fd, std::uint8_t len, const std::uint8_t* d, CanHelmValue& out) noexcept {
  if (fd || len != 6) return false;
  const auto thr = static_cast<std::int16_t>(d[0] | (d[1] << 8));
  const auto rud = static_cast<std::int16_t>(d[2] | (d[3] << 8));
  if (thr < -10000 || thr > 10000 || rud < -6000 || rud > 6000) return false;
  if ((d[5] & 0x01u) == 0) return false;
  out.throttle = thr * 1e-4;
  out.rudder_rad = deg_to_rad(rud * 0.01);
  out.counter = d[4];
  return true;
}

void encode_can_helm(double throttle, double rudder_rad, std::uint8_t counter,
                     std::uint8_t* d) noexcept {
  const double t = std::clamp(throttle, -1.0, 1.0);
  const double r = std::clamp(rad_to_deg(rudder_rad), -60.0, 60.0);
  const auto ti = static_cast<std::int16_t>(std::lround(t * 1e4));
  const auto ri = static_cast<std::int16_t>(std::lround(r * 100.0));
  d[0] = static_cast<std::uint8_t>(ti & 0xFF);
  d[1] = static_cast<std::uint8_t>((ti >> 8) & 0xFF);
  d[2] = static_cast<std::uint8_t>(ri & 0xFF);
  d[3] = static_cast<std::uint8_t>((ri >> 8) & 0xFF);
  d[4] = counter;
  d[5] = 0x01;
}

double scale_axis(int value, const AxisRange& r, bool invert) noexcept {
  if (r.max <= r.min) return 0.0;
  const double mid = 0.5 * (static_cast<double>(r.min) + static_cast<double>(r.max));
  const double half = 0.5 * (static_cast<double>(r.max) - static_cast<double>(r.min));
  double v = std::clamp((static_cast<double>(value) - mid) / half, -1.0, 1.0);
  return invert ? -v : v;
}

void EvdevHelm::start(const Options& opt, HelmSeqlock& out) {
  stop();
  opt_ = opt;
  out_ = &out;
  fd_ = ::open(opt.device.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0)
    throw std::runtime_error("helm: evdev device " + opt.device + ": " + std::strerror(errno) +
                             " (plug the gamepad in, check /dev/input/by-id/, or set "
                             "helm.source to scenario/can/fixed)");
  auto range_of = [&](int axis, AxisRange& r) {
    input_absinfo ai{};
    if (ioctl(fd_, EVIOCGABS(axis), &ai) != 0) {
      const int e = errno;
      ::close(fd_);
      fd_ = -1;
      throw std::runtime_error("helm: evdev device " + opt.device + " has no absolute axis " +
                               std::to_string(axis) + " (" + std::strerror(e) +
                               "); set helm.evdev_*_axis (see `evtest`)");
    }
    r.min = ai.minimum;
    r.max = ai.maximum;
  };
  range_of(opt.throttle_axis, thr_range_);
  range_of(opt.rudder_axis, rud_range_);
  stop_.store(false);
  thread_ = std::thread([this] { run(); });
}

void EvdevHelm::stop() noexcept {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
}

void EvdevHelm::run() noexcept {
  pthread_setname_np(pthread_self(), "wc-helm-evdev");
  if (opt_.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(opt_.cpu, &set);
    pthread_setaffinity_np(pthread_self(), sizeof set, &set);
  }
  HelmSample s{};
  s.source = static_cast<std::uint8_t>(HelmSource::kEvdev);
  bool dirty = false;
  while (!stop_.load()) {
    pollfd p{fd_, POLLIN, 0};
    if (poll(&p, 1, 100) <= 0) continue;
    if (p.revents & (POLLERR | POLLHUP)) {
      // Device unplugged: hold neutral throttle (a helm that vanished must not keep power on).
      s.throttle = 0.0;
      s.seq++;
      timespec ts{};
      clock_gettime(CLOCK_MONOTONIC, &ts);
      s.input_ns = static_cast<time_ns>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
      out_->write(s);
      break;
    }
    input_event ev[32];
    const ssize_t n = ::read(fd_, ev, sizeof ev);
    if (n <= 0) continue;
    for (std::size_t i = 0; i < static_cast<std::size_t>(n) / sizeof(input_event); ++i) {
      events_.fetch_add(1, std::memory_order_relaxed);
      if (ev[i].type == EV_ABS && ev[i].code == opt_.throttle_axis) {
        s.throttle = scale_axis(ev[i].value, thr_range_, opt_.invert_throttle);
        dirty = true;
      } else if (ev[i].type == EV_ABS && ev[i].code == opt_.rudder_axis) {
        s.rudder_rad = scale_axis(ev[i].value, rud_range_, false) * opt_.max_rudder_rad;
        dirty = true;
      } else if (ev[i].type == EV_SYN && dirty) {
        timespec ts{};
        clock_gettime(CLOCK_MONOTONIC, &ts);
        s.input_ns = static_cast<time_ns>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
        s.seq++;
        out_->write(s);
        dirty = false;
      }
    }
  }
}

}  // namespace wavecue::rt
