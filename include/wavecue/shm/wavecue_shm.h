/* wavecue shared-memory layout for image generators and other readers.  Plain C11 (also
 * valid C++20, where the atomics are std::atomic<uint64_t> of the same size and alignment).
 *
 * The controller (`wavecue run`) creates the POSIX shared-memory object named in
 * config/rt/default.yaml (shm.name, default "/wavecue") with O_EXCL, mode 0640, and publishes the
 * simulator state into it several hundred times a second. Readers open it READ-ONLY
 * (shm_open O_RDONLY, mmap PROT_READ): they cannot disturb the writer, whatever they do.
 *
 * Layout (all fields 8-byte, little-endian host order, lock-free 8-byte atomics only):
 *   header    magic, abi_version, segment_size, payload_words, writer_pid, created_ns
 *   heartbeat CLOCK_MONOTONIC ns of the last publish (stale when it stops moving)
 *   seq       seqlock sequence: odd while a write is in progress
 *   words[]   the payload (struct wavecue_shm_frame) as 64-bit words
 *
 * Reading (the seqlock protocol; wavecue_shm_read() below does it):
 *   s1 = load_acquire(seq); if odd: retry
 *   copy words[] with relaxed loads; acquire fence
 *   s2 = load_relaxed(seq); if s1 != s2: retry (a write overlapped), else the copy is whole.
 * Check magic, abi_version and segment_size once after mapping; refuse anything else.
 * Stale: heartbeat older than ~0.2 s (CLOCK_MONOTONIC is system-wide), or writer_pid gone.
 *
 * Frames and units (docs/conventions.md): SI, world NED (x north, y east, z down), body FRD,
 * quaternions (w, x, y, z) rotating body -> world. The sea surface is z = -eta(x, y, t) with
 *   eta = sum_i A_i sin(k_i (D_i . (x, y)) - omega_i t + phi_i),   k_i = 2 pi / L_i,
 *   horizontal Gerstner displacement Q_i A_i D_i cos(same argument),
 * t = sim_time_ns * 1e-9, D_i = (cos dir_i, sin dir_i) (direction the wave travels, from north
 * toward east). Render the same sea with these components and the boat sits on it.
 *
 * Example reader: src/shm/example_reader.c (built as wavecue_shm_example_reader).
 */
#ifndef WAVECUE_SHM_H
#define WAVECUE_SHM_H

#include <stdint.h>

#ifdef __cplusplus
#include <atomic>
#define WAVECUE_SHM_ATOMIC_U64 std::atomic<std::uint64_t>
extern "C" {
#else
#include <stdatomic.h>
#define WAVECUE_SHM_ATOMIC_U64 _Atomic uint64_t
#endif

#define WAVECUE_SHM_MAGIC 0x4D48534555435657ull /* "WVCUESHM" little-endian */
#define WAVECUE_SHM_ABI_VERSION 1u
#define WAVECUE_SHM_MAX_WAVES 64
#define WAVECUE_SHM_DEFAULT_NAME "/wavecue"
#define WAVECUE_SHM_STALE_NS 200000000LL /* heartbeat older than 0.2 s: writer gone */

/* Safety states (wavecue safety layer). */
enum wavecue_shm_safety_state {
  WAVECUE_SAFETY_OFF = 0,
  WAVECUE_SAFETY_SETTLED = 1,
  WAVECUE_SAFETY_ENGAGING = 2,
  WAVECUE_SAFETY_ENGAGED = 3,
  WAVECUE_SAFETY_PARKING = 4,
  WAVECUE_SAFETY_FAULT = 5,
  WAVECUE_SAFETY_ESTOP = 6
};

/* One Gerstner wave component (see the formula above). */
typedef struct wavecue_shm_wave {
  double amplitude_m;
  double wavelength_m;
  double direction_rad;  /* direction of travel, from north toward east */
  double omega_rad_s;    /* angular frequency (deep water: sqrt(g k)) */
  double phase_rad;
  double steepness_q;    /* Gerstner Q_i, 0..1/(k A N) */
} wavecue_shm_wave;

/* The payload a reader gets, whole, from one publish. */
typedef struct wavecue_shm_frame {
  uint64_t frame;          /* publish counter, +1 per publish */
  int64_t publish_mono_ns; /* writer's CLOCK_MONOTONIC at publish */
  int64_t sim_time_ns;     /* simulation time of the state below */
  uint64_t physics_step;   /* physics step counter of that state */
  /* boat */
  double p_WB_m[3];        /* position of the boat reference point, world NED */
  double q_WB[4];          /* attitude, (w, x, y, z), body FRD -> world NED */
  double rpy_WB_rad[3];    /* same attitude as roll, pitch, yaw (ZYX), for convenience */
  double v_WB_B_m_s[3];    /* linear velocity, body axes */
  double w_WB_B_rad_s[3];  /* angular velocity, body axes */
  double a_WB_B_m_s2[3];   /* linear acceleration, body axes */
  double engine_rpm;
  double speed_kn;
  /* helm */
  double throttle;         /* -1 (full astern) .. 1 (full ahead) */
  double rudder_rad;       /* positive: turn to starboard */
  /* environment */
  double wind_W_m_s[3];    /* wind velocity (where the air goes), world NED */
  double current_W_m_s[3]; /* surface current / swell drift, world NED */
  uint64_t sea_generation; /* +1 whenever the wave components below change */
  uint64_t wave_count;     /* valid entries of waves[] */
  /* platform */
  double platform_pose[6]; /* x, y, z (m, FRD, +z down), roll, pitch, yaw (rad) from home */
  double leg_length_m[6];  /* commanded leg lengths after the safety layer */
  double leg_actual_m[6];  /* leg positions reported by the drives (NaN if unknown) */
  uint64_t safety_state;   /* enum wavecue_shm_safety_state */
  uint64_t safety_faults;  /* latched fault bits (safety layer's codes) */
  uint64_t reserved[8];
  wavecue_shm_wave waves[WAVECUE_SHM_MAX_WAVES];
} wavecue_shm_frame;

#define WAVECUE_SHM_PAYLOAD_WORDS (sizeof(wavecue_shm_frame) / 8u)

typedef struct wavecue_shm_segment {
  WAVECUE_SHM_ATOMIC_U64 magic;
  WAVECUE_SHM_ATOMIC_U64 abi_version;
  WAVECUE_SHM_ATOMIC_U64 segment_size;   /* sizeof(wavecue_shm_segment) */
  WAVECUE_SHM_ATOMIC_U64 payload_words;  /* WAVECUE_SHM_PAYLOAD_WORDS */
  WAVECUE_SHM_ATOMIC_U64 writer_pid;
  WAVECUE_SHM_ATOMIC_U64 created_mono_ns;
  WAVECUE_SHM_ATOMIC_U64 heartbeat_mono_ns;
  WAVECUE_SHM_ATOMIC_U64 pad0;
  WAVECUE_SHM_ATOMIC_U64 seq;            /* on its own 64-byte line (offset 64) */
  WAVECUE_SHM_ATOMIC_U64 pad1[7];
  WAVECUE_SHM_ATOMIC_U64 words[WAVECUE_SHM_PAYLOAD_WORDS];
} wavecue_shm_segment;

/* Results of wavecue_shm_read / wavecue_shm_check. */
enum wavecue_shm_status {
  WAVECUE_SHM_OK = 0,
  WAVECUE_SHM_BUSY = 1,      /* writer mid-write on every retry: try again later */
  WAVECUE_SHM_NO_DATA = 2,   /* nothing published yet */
  WAVECUE_SHM_BAD_MAGIC = 3, /* not a wavecue segment */
  WAVECUE_SHM_BAD_ABI = 4,   /* built for another layout: update the header */
  WAVECUE_SHM_BAD_SIZE = 5
};

#ifdef __cplusplus
}  /* extern "C" */
static_assert(sizeof(std::atomic<std::uint64_t>) == 8 && alignof(std::atomic<std::uint64_t>) == 8);
static_assert(std::atomic<std::uint64_t>::is_always_lock_free);
static_assert(sizeof(wavecue_shm_frame) % 8 == 0);
#else
_Static_assert(sizeof(_Atomic uint64_t) == 8, "8-byte atomics");
_Static_assert(sizeof(wavecue_shm_frame) % 8 == 0, "payload in whole words");
#include <string.h>

/* Validates a mapped segment (call once after mmap). `mapped_size` is the file size. */
static inline int wavecue_shm_check(const wavecue_shm_segment* s, uint64_t mapped_size) {
  if (mapped_size < 64 || atomic_load_explicit(&s->magic, memory_order_acquire) != WAVECUE_SHM_MAGIC)
    return WAVECUE_SHM_BAD_MAGIC;
  if (atomic_load_explicit(&s->abi_version, memory_order_relaxed) != WAVECUE_SHM_ABI_VERSION)
    return WAVECUE_SHM_BAD_ABI;
  if (atomic_load_explicit(&s->segment_size, memory_order_relaxed) != sizeof(wavecue_shm_segment) ||
      mapped_size < sizeof(wavecue_shm_segment) ||
      atomic_load_explicit(&s->payload_words, memory_order_relaxed) != WAVECUE_SHM_PAYLOAD_WORDS)
    return WAVECUE_SHM_BAD_SIZE;
  return WAVECUE_SHM_OK;
}

/* One consistent copy of the payload, at most max_retries + 1 attempts. */
static inline int wavecue_shm_read(const wavecue_shm_segment* s, wavecue_shm_frame* out,
                                   int max_retries) {
  uint64_t tmp[WAVECUE_SHM_PAYLOAD_WORDS];
  for (int attempt = 0; attempt <= max_retries; ++attempt) {
    const uint64_t s1 = atomic_load_explicit(&s->seq, memory_order_acquire);
    if (s1 == 0) return WAVECUE_SHM_NO_DATA;
    if (s1 & 1u) continue;
    for (unsigned i = 0; i < WAVECUE_SHM_PAYLOAD_WORDS; ++i)
      tmp[i] = atomic_load_explicit(&s->words[i], memory_order_relaxed);
    atomic_thread_fence(memory_order_acquire);
    if (atomic_load_explicit(&s->seq, memory_order_relaxed) == s1) {
      memcpy(out, tmp, sizeof *out);
      return WAVECUE_SHM_OK;
    }
  }
  return WAVECUE_SHM_BUSY;
}
#endif

#endif /* WAVECUE_SHM_H */
