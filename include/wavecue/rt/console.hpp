#pragma once
// Operator console transport: a Unix domain stream socket guarded by file permissions (the
// socket file is chmod'ed to the configured mode, 0660 by default: owner and group may
// command, others get EACCES from the kernel on connect).
//
// Protocol: the client sends ONE line (a command, at most 1 KiB), the server answers with ONE
// line of JSON and closes: {"ok":true,...} or {"ok":false,"error":"..."}. A non-RT thread
// serves it; the handler (the controller) validates the command completely and pushes it into
// an SPSC ring for the RT thread: a bad command changes nothing, and the RT side never locks.
//
// A socket file left by a dead controller is detected (connect refused) and replaced; a live
// one (connect accepted) makes start() refuse with a clear message.

#include <atomic>
#include <functional>
#include <string>
#include <thread>

#include "wavecue/core/conventions.hpp"

namespace wavecue::rt {

class ConsoleServer {
 public:
  using Handler = std::function<std::string(const std::string& line)>;

  ConsoleServer() = default;
  ~ConsoleServer() { stop(); }
  ConsoleServer(const ConsoleServer&) = delete;
  ConsoleServer& operator=(const ConsoleServer&) = delete;

  /// Binds, chmods, listens and starts the serving thread. Throws std::runtime_error.
  void start(const std::string& path, unsigned mode, Handler handler, int cpu = -1);
  void stop() noexcept;
  std::uint64_t requests() const noexcept { return requests_.load(); }

 private:
  void serve() noexcept;
  std::string path_;
  Handler handler_;
  int fd_ = -1;
  int cpu_ = -1;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> requests_{0};
  std::thread thread_;
};

/// Client side: sends `line`, returns the server's one-line answer. Throws std::runtime_error
/// with a clear message (no controller at that path, permission denied, timeout).
std::string console_request(const std::string& path, const std::string& line,
                            int timeout_ms = 2000);

}  // namespace wavecue::rt
