#include "wavecue/rt/console.hpp"

#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>
#include <pthread.h>
#include <sched.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace wavecue::rt {
namespace {

sockaddr_un address_of(const std::string& path) {
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  if (path.size() >= sizeof a.sun_path)
    throw std::runtime_error("console socket path too long: " + path);
  std::memcpy(a.sun_path, path.c_str(), path.size() + 1);
  return a;
}

std::string err(const std::string& what, int e) { return what + ": " + std::strerror(e); }

// Reads one line (up to max bytes) with a timeout. Returns false on timeout / error / EOF
// without a newline and with nothing read.
bool read_line(int fd, std::string& out, std::size_t max, int timeout_ms) {
  out.clear();
  char buf[256];
  while (out.size() <= max) {
    pollfd p{fd, POLLIN, 0};
    const int r = poll(&p, 1, timeout_ms);
    if (r <= 0) return false;
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return !out.empty();
    out.append(buf, static_cast<std::size_t>(n));
    const auto nl = out.find('\n');
    if (nl != std::string::npos) {
      out.resize(nl);
      return true;
    }
  }
  return false;  // too long
}

void write_all(int fd, const std::string& s) {
  std::size_t off = 0;
  for (int guard = 0; off < s.size() && guard < 1000; ++guard) {
    const ssize_t n = ::send(fd, s.data() + off, s.size() - off, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    off += static_cast<std::size_t>(n);
  }
}

}  // namespace

void ConsoleServer::start(const std::string& path, unsigned mode, Handler handler, int cpu) {
  stop();
  path_ = path;
  handler_ = std::move(handler);
  cpu_ = cpu;
  const sockaddr_un addr = address_of(path);
  struct stat st {};
  if (lstat(path.c_str(), &st) == 0) {
    if (!S_ISSOCK(st.st_mode))
      throw std::runtime_error("console socket path " + path + " exists and is not a socket; "
                               "not touching it (choose another console.socket)");
    const int probe = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    const bool live = probe >= 0 &&
        connect(probe, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) == 0;
    if (probe >= 0) close(probe);
    if (live)
      throw std::runtime_error("console socket " + path + " is served by a running controller; "
                               "stop it first (wavecue ctl status shows it)");
    unlink(path.c_str());  // stale: left by a controller that died
  }
  fd_ = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw std::runtime_error(err("console socket", errno));
  // Bind with a umask that keeps the socket closed until chmod gives it its exact mode.
  const mode_t old = umask(0077);
  const int rc = bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr);
  const int e = errno;
  umask(old);
  if (rc != 0) {
    close(fd_);
    fd_ = -1;
    throw std::runtime_error(err("console socket " + path + ": bind", e));
  }
  if (chmod(path.c_str(), mode) != 0 || listen(fd_, 8) != 0) {
    const int e2 = errno;
    close(fd_);
    fd_ = -1;
    unlink(path.c_str());
    throw std::runtime_error(err("console socket " + path, e2));
  }
  stop_.store(false);
  thread_ = std::thread([this] { serve(); });
}

void ConsoleServer::stop() noexcept {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
  if (fd_ >= 0) {
    close(fd_);
    fd_ = -1;
    unlink(path_.c_str());
  }
}

void ConsoleServer::serve() noexcept {
  pthread_setname_np(pthread_self(), "wc-console");
  if (cpu_ >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cpu_, &set);
    pthread_setaffinity_np(pthread_self(), sizeof set, &set);
  }
  while (!stop_.load()) {
    pollfd p{fd_, POLLIN, 0};
    if (poll(&p, 1, 100) <= 0) continue;
    const int c = accept4(fd_, nullptr, nullptr, SOCK_CLOEXEC);
    if (c < 0) continue;
    std::string line;
    std::string reply;
    try {
      if (!read_line(c, line, 1024, 1000)) {
        reply = nlohmann::json{{"ok", false},
                               {"error", "no command line received (or longer than 1024 bytes)"}}
                    .dump();
      } else {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        reply = handler_(line);
      }
    } catch (const std::exception& ex) {
      reply = nlohmann::json{{"ok", false}, {"error", std::string("internal: ") + ex.what()}}.dump();
    }
    write_all(c, reply + "\n");
    close(c);
    requests_.fetch_add(1);
  }
}

std::string console_request(const std::string& path, const std::string& line, int timeout_ms) {
  const sockaddr_un addr = address_of(path);
  const int fd = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) throw std::runtime_error(err("socket", errno));
  if (connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    const int e = errno;
    close(fd);
    if (e == ENOENT || e == ECONNREFUSED)
      throw std::runtime_error("no controller at " + path + " (is `wavecue run` running? " +
                               std::strerror(e) + ")");
    if (e == EACCES)
      throw std::runtime_error("permission denied on " + path +
                               " (the console is limited to the controller's user and group)");
    throw std::runtime_error(err("connect " + path, e));
  }
  write_all(fd, line + "\n");
  shutdown(fd, SHUT_WR);
  std::string reply;
  const bool ok = read_line(fd, reply, 1 << 20, timeout_ms);
  close(fd);
  if (!ok) throw std::runtime_error("no answer from the controller at " + path + " within " +
                                    std::to_string(timeout_ms) + " ms");
  return reply;
}

}  // namespace wavecue::rt
