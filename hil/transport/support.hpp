#pragma once
// Helpers for the transport HIL tests: shell commands, a background candump, clocks.
// The tests run inside the vcan bench (hil/bench/run-in-bench.sh), as root in their own kernel
// or network namespace, so they may reconfigure vcan1 (they put it back as they found it).

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "wavecue/core/conventions.hpp"

extern char** environ;

namespace wavecue::hil {

inline time_ns mono_now() {
  struct timespec ts {};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<time_ns>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
}

inline time_ns real_now() {
  struct timespec ts {};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<time_ns>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
}

/// Runs a shell command; returns its exit status (or -1 if it did not exit normally).
inline int sh(const std::string& cmd) {
  const int r = std::system(cmd.c_str());
  if (r == -1 || !WIFEXITED(r)) return -1;
  return WEXITSTATUS(r);
}

/// Runs a shell command and returns its stdout (stderr with it if merge).
inline std::string sh_out(const std::string& cmd, int* status = nullptr) {
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return out;
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  const int r = pclose(p);
  if (status != nullptr) *status = (r != -1 && WIFEXITED(r)) ? WEXITSTATUS(r) : -1;
  return out;
}

inline std::string read_file(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

inline std::string temp_path(const std::string& stem) {
  const char* d = std::getenv("TMPDIR");
  return std::string(d != nullptr && *d != '\0' ? d : "/tmp") + "/wavecue-hil-" + stem + "-" +
         std::to_string(getpid());
}

/// A background process (e.g. candump) started with posix_spawn, stdout to a file.
class Background {
 public:
  Background(const std::vector<std::string>& argv, const std::string& out_path) {
    std::vector<char*> a;
    for (const auto& s : argv) a.push_back(const_cast<char*>(s.c_str()));
    a.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ok_ = posix_spawnp(&pid_, a[0], &fa, nullptr, a.data(), environ) == 0;
    posix_spawn_file_actions_destroy(&fa);
  }
  ~Background() { stop(); }
  bool ok() const { return ok_; }
  void stop() {
    if (ok_ && pid_ > 0) {
      kill(pid_, SIGINT);
      int st = 0;
      waitpid(pid_, &st, 0);
      pid_ = -1;
    }
  }

 private:
  pid_t pid_ = -1;
  bool ok_ = false;
};

/// Polls `pred` every 20 ms until it is true or `timeout_s` passed.
template <class Pred>
bool wait_until(Pred pred, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return pred();
}

}  // namespace wavecue::hil
