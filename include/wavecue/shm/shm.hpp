#pragma once
// C++ side of the shared-memory segment for the visual system (layout: wavecue_shm.h).
//
// Publisher (the controller): creates the POSIX shm object with O_CREAT|O_EXCL, mode 0640
// (fchmod'ed, independent of umask), sizes and maps it, fills the header, writes the magic
// last (release) so a reader that sees the magic sees a valid header. publish() is the
// seqlock write: wait-free, noexcept, no allocation, no system call (≤ 1 µs, benchmarked).
// The 64 wave components (≈ 3 KiB) are rewritten only when sea_generation changes: unchanged
// words stay valid under the seqlock, so a reader still gets one whole frame.
//
// A segment left by a writer that died (kill -9, power cut of the process): create() finds
// the name taken, maps it read-only and looks: wavecue magic, writer_pid no longer alive or
// heartbeat older than the stale limit -> it says so on stderr, unlinks it and creates a new
// one. A live writer (pid alive and heartbeat fresh) -> refused with its pid. Anything not a
// wavecue segment -> refused (it is not ours to delete).
//
// Reader: shm_open O_RDONLY, mmap PROT_READ; only loads, so it cannot disturb the writer.

#include <cstdint>
#include <optional>
#include <string>

#include "wavecue/core/conventions.hpp"
#include "wavecue/shm/wavecue_shm.h"

namespace wavecue::shm {

using Frame = wavecue_shm_frame;
using Segment = wavecue_shm_segment;
inline constexpr std::size_t kPayloadWords = WAVECUE_SHM_PAYLOAD_WORDS;

/// Validates a shm name as POSIX wants it: "/name", no other slash, 2..255 chars.
bool valid_name(const std::string& name, std::string* why = nullptr);

class Publisher {
 public:
  /// Creates the segment; throws std::runtime_error with a clear message on failure.
  /// `stale_after` decides when an existing segment's heartbeat counts as dead.
  explicit Publisher(const std::string& name, time_ns now,
                     time_ns stale_after = WAVECUE_SHM_STALE_NS);
  ~Publisher();
  Publisher(const Publisher&) = delete;
  Publisher& operator=(const Publisher&) = delete;

  /// Seqlock write of one frame. `frame.frame` and `publish_mono_ns` are set here.
  void publish(Frame frame, time_ns now) noexcept;

  const std::string& name() const noexcept { return name_; }
  std::uint64_t frames() const noexcept { return frames_; }
  /// Non-empty if a stale segment was found and replaced (what was done, for the log).
  const std::string& stale_note() const noexcept { return stale_note_; }

 private:
  std::string name_;
  Segment* seg_ = nullptr;
  std::uint64_t frames_ = 0;
  std::uint64_t seq_ = 0;
  std::uint64_t last_sea_generation_ = UINT64_MAX;
  std::string stale_note_;
};

enum class ReadResult { kOk, kBusy, kNoData };

struct Liveness {
  std::uint64_t writer_pid = 0;  // 0: the writer closed the segment on a clean exit
  bool pid_alive = false;
  time_ns heartbeat_age = 0;     // now − last publish
  bool stale = true;             // writer gone or heartbeat older than the limit
};

class Reader {
 public:
  /// Opens read-only. nullopt with *error set if missing, not wavecue, or another ABI.
  static std::optional<Reader> open(const std::string& name, std::string* error);
  Reader(Reader&&) noexcept;
  Reader& operator=(Reader&&) noexcept;
  ~Reader();

  ReadResult read(Frame& out, int max_retries = 64) const noexcept;
  Liveness liveness(time_ns now, time_ns stale_after = WAVECUE_SHM_STALE_NS) const noexcept;
  const Segment* segment() const noexcept { return seg_; }

 private:
  Reader() = default;
  const Segment* seg_ = nullptr;
  std::size_t size_ = 0;
};

/// True if a process with this pid exists (kill(pid, 0) succeeds or says EPERM).
bool pid_alive(std::uint64_t pid) noexcept;

}  // namespace wavecue::shm
