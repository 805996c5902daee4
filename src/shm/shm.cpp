#include "wavecue/shm/shm.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace wavecue::shm {
namespace {

constexpr std::size_t kWavesWord = offsetof(wavecue_shm_frame, waves) / 8;
static_assert(offsetof(wavecue_shm_frame, waves) % 8 == 0);
static_assert(offsetof(wavecue_shm_segment, seq) == 64);
static_assert(offsetof(wavecue_shm_segment, words) == 128);

std::string errstr(int e) { return std::strerror(e); }


// Looks at an existing segment. Returns "" if it is stale (safe to remove), otherwise throws.
std::string inspect_existing(const std::string& name, time_ns now, time_ns stale_after) {
  const int fd = shm_open(name.c_str(), O_RDONLY, 0);
  if (fd < 0) return "vanished";  // removed meanwhile: just retry
  struct stat st {};
  fstat(fd, &st);
  const auto size = static_cast<std::size_t>(st.st_size);
  if (size < sizeof(Segment)) {
    close(fd);
    throw std::runtime_error("shared memory " + name + " exists (" + std::to_string(size) +
                             " bytes) and is not a wavecue segment of this version; remove "
                             "/dev/shm" + name + " if nothing else uses it");
  }
  void* p = mmap(nullptr, sizeof(Segment), PROT_READ, MAP_SHARED, fd, 0);
  close(fd);
  if (p == MAP_FAILED) throw std::runtime_error("shared memory " + name + ": mmap: " + errstr(errno));
  const auto* s = static_cast<const Segment*>(p);
  const std::uint64_t magic = s->magic.load(std::memory_order_acquire);
  const std::uint64_t pid = s->writer_pid.load(std::memory_order_relaxed);
  const auto hb = static_cast<time_ns>(s->heartbeat_mono_ns.load(std::memory_order_relaxed));
  munmap(p, sizeof(Segment));
  if (magic != WAVECUE_SHM_MAGIC)
    throw std::runtime_error("shared memory " + name + " exists and is not a wavecue segment "
                             "(bad magic); not touching it: choose another shm.name or remove "
                             "/dev/shm" + name);
  const bool alive = pid != 0 && pid_alive(pid);
  const time_ns age = now - hb;
  if (alive && age < stale_after && pid != static_cast<std::uint64_t>(getpid()))
    throw std::runtime_error("shared memory " + name + " is in use by a running controller (pid " +
                             std::to_string(pid) + ", last publish " +
                             std::to_string(age / kNsPerMs) + " ms ago); stop it first");
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "shared memory %s: stale segment found (writer pid %llu %s, last publish %.1f s "
                "ago): removed and recreated",
                name.c_str(), static_cast<unsigned long long>(pid),
                pid == 0 ? "exited cleanly" : (alive ? "alive but silent" : "is dead"),
                to_seconds(age));
  return buf;
}

}  // namespace

bool valid_name(const std::string& name, std::string* why) {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (name.size() < 2 || name.size() > 255) return fail("must be 2..255 characters");
  if (name[0] != '/') return fail("must start with '/'");
  if (name.find('/', 1) != std::string::npos) return fail("must contain no '/' after the first");
  return true;
}

bool pid_alive(std::uint64_t pid) noexcept {
  if (pid == 0 || pid > 0x7fffffff) return false;
  return kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

Publisher::Publisher(const std::string& name, time_ns now, time_ns stale_after) : name_(name) {
  std::string why;
  if (!valid_name(name, &why)) throw std::runtime_error("shm name '" + name + "' " + why);
  int fd = -1;
  for (int attempt = 0; attempt < 2 && fd < 0; ++attempt) {
    fd = shm_open(name.c_str(), O_CREAT | O_EXCL | O_RDWR, 0640);
    if (fd >= 0) break;
    if (errno != EEXIST)
      throw std::runtime_error("shared memory " + name + ": shm_open: " + errstr(errno) +
                               " (is /dev/shm mounted and writable?)");
    if (attempt == 1) break;
    const std::string note = inspect_existing(name, now, stale_after);
    if (note != "vanished") {
      stale_note_ = note;
      std::fprintf(stderr, "wavecue: %s\n", note.c_str());
      shm_unlink(name.c_str());
    }
  }
  if (fd < 0)
    throw std::runtime_error("shared memory " + name + ": could not create it exclusively (" +
                             errstr(errno) + ")");
  fchmod(fd, 0640);  // exactly 0640 whatever the umask
  if (ftruncate(fd, sizeof(Segment)) != 0) {
    const int e = errno;
    close(fd);
    shm_unlink(name.c_str());
    throw std::runtime_error("shared memory " + name + ": ftruncate: " + errstr(e));
  }
  void* p = mmap(nullptr, sizeof(Segment), PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  const int e = errno;
  close(fd);
  if (p == MAP_FAILED) {
    shm_unlink(name.c_str());
    throw std::runtime_error("shared memory " + name + ": mmap: " + errstr(e));
  }
  seg_ = static_cast<Segment*>(p);  // zero-filled by ftruncate
  seg_->abi_version.store(WAVECUE_SHM_ABI_VERSION, std::memory_order_relaxed);
  seg_->segment_size.store(sizeof(Segment), std::memory_order_relaxed);
  seg_->payload_words.store(kPayloadWords, std::memory_order_relaxed);
  seg_->writer_pid.store(static_cast<std::uint64_t>(getpid()), std::memory_order_relaxed);
  seg_->created_mono_ns.store(static_cast<std::uint64_t>(now), std::memory_order_relaxed);
  seg_->heartbeat_mono_ns.store(static_cast<std::uint64_t>(now), std::memory_order_relaxed);
  seg_->magic.store(WAVECUE_SHM_MAGIC, std::memory_order_release);
}

Publisher::~Publisher() {
  if (!seg_) return;
  seg_->writer_pid.store(0, std::memory_order_release);  // "writer exited cleanly"
  munmap(seg_, sizeof(Segment));
  shm_unlink(name_.c_str());
}

void Publisher::publish(Frame frame, time_ns now) noexcept {
  frame.frame = ++frames_;
  frame.publish_mono_ns = now;
  std::uint64_t w[kPayloadWords];
  std::memcpy(w, &frame, sizeof frame);
  const bool sea_changed = frame.sea_generation != last_sea_generation_;
  last_sea_generation_ = frame.sea_generation;
  const std::size_t n = sea_changed ? kPayloadWords : kWavesWord;
  seg_->seq.store(seq_ + 1, std::memory_order_relaxed);
  std::atomic_thread_fence(std::memory_order_release);
  for (std::size_t i = 0; i < n; ++i) seg_->words[i].store(w[i], std::memory_order_relaxed);
  seq_ += 2;
  seg_->seq.store(seq_, std::memory_order_release);
  seg_->heartbeat_mono_ns.store(static_cast<std::uint64_t>(now), std::memory_order_relaxed);
}

std::optional<Reader> Reader::open(const std::string& name, std::string* error) {
  auto fail = [&](const std::string& m) -> std::optional<Reader> {
    if (error) *error = m;
    return std::nullopt;
  };
  std::string why;
  if (!valid_name(name, &why)) return fail("shm name '" + name + "' " + why);
  const int fd = shm_open(name.c_str(), O_RDONLY, 0);
  if (fd < 0) {
    if (errno == ENOENT) return fail("no shared memory " + name + " (is the controller running?)");
    return fail("shared memory " + name + ": " + errstr(errno));
  }
  struct stat st {};
  fstat(fd, &st);
  const auto size = static_cast<std::size_t>(st.st_size);
  if (size < sizeof(Segment)) {
    close(fd);
    return fail("shared memory " + name + " has " + std::to_string(size) + " bytes, expected " +
                std::to_string(sizeof(Segment)) + " (not initialised, or another ABI)");
  }
  void* p = mmap(nullptr, size, PROT_READ, MAP_SHARED, fd, 0);
  close(fd);
  if (p == MAP_FAILED) return fail("shared memory " + name + ": mmap: " + errstr(errno));
  const auto* s = static_cast<const Segment*>(p);
  std::string bad;
  if (s->magic.load(std::memory_order_acquire) != WAVECUE_SHM_MAGIC) bad = "bad magic (not a wavecue segment, or not initialised yet)";
  else if (s->abi_version.load() != WAVECUE_SHM_ABI_VERSION)
    bad = "ABI version " + std::to_string(s->abi_version.load()) + ", this reader knows " +
          std::to_string(WAVECUE_SHM_ABI_VERSION);
  else if (s->segment_size.load() != sizeof(Segment) || s->payload_words.load() != kPayloadWords)
    bad = "layout size differs from this reader's";
  if (!bad.empty()) {
    munmap(p, size);
    return fail("shared memory " + name + ": " + bad);
  }
  Reader r;
  r.seg_ = s;
  r.size_ = size;
  return r;
}

Reader::Reader(Reader&& o) noexcept : seg_(o.seg_), size_(o.size_) { o.seg_ = nullptr; }
Reader& Reader::operator=(Reader&& o) noexcept {
  if (this != &o) {
    if (seg_) munmap(const_cast<Segment*>(seg_), size_);
    seg_ = o.seg_;
    size_ = o.size_;
    o.seg_ = nullptr;
  }
  return *this;
}
Reader::~Reader() {
  if (seg_) munmap(const_cast<Segment*>(seg_), size_);
}

ReadResult Reader::read(Frame& out, int max_retries) const noexcept {
  std::uint64_t tmp[kPayloadWords];
  for (int attempt = 0; attempt <= max_retries; ++attempt) {
    const std::uint64_t s1 = seg_->seq.load(std::memory_order_acquire);
    if (s1 == 0) return ReadResult::kNoData;
    if (s1 & 1u) continue;
    for (std::size_t i = 0; i < kPayloadWords; ++i) tmp[i] = seg_->words[i].load(std::memory_order_relaxed);
    std::atomic_thread_fence(std::memory_order_acquire);
    if (seg_->seq.load(std::memory_order_relaxed) == s1) {
      std::memcpy(&out, tmp, sizeof out);
      return ReadResult::kOk;
    }
  }
  return ReadResult::kBusy;
}

Liveness Reader::liveness(time_ns now, time_ns stale_after) const noexcept {
  Liveness l;
  l.writer_pid = seg_->writer_pid.load(std::memory_order_acquire);
  l.pid_alive = pid_alive(l.writer_pid);
  l.heartbeat_age = now - static_cast<time_ns>(seg_->heartbeat_mono_ns.load(std::memory_order_relaxed));
  l.stale = !l.pid_alive || l.heartbeat_age > stale_after;
  return l;
}

}  // namespace wavecue::shm
