/* Example reader for image-generator integrators: plain C11, only wavecue_shm.h.
 *   cc -std=c11 -I include src/shm/example_reader.c -o reader [-lrt]
 *   ./reader [/wavecue] [count]
 * Prints the boat pose and the sea once per read (10 Hz) and says when the data is stale. */
#define _POSIX_C_SOURCE 200809L
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "wavecue/shm/wavecue_shm.h"

int main(int argc, char** argv) {
  const char* name = argc > 1 ? argv[1] : WAVECUE_SHM_DEFAULT_NAME;
  const int count = argc > 2 ? atoi(argv[2]) : 10;
  int fd = shm_open(name, O_RDONLY, 0);
  if (fd < 0) { perror(name); return 1; }
  struct stat st;
  if (fstat(fd, &st) != 0) { perror("fstat"); return 1; }
  const wavecue_shm_segment* seg = mmap(NULL, (size_t)st.st_size, PROT_READ, MAP_SHARED, fd, 0);
  close(fd);
  if (seg == MAP_FAILED) { perror("mmap"); return 1; }
  int rc = wavecue_shm_check(seg, (uint64_t)st.st_size);
  if (rc != WAVECUE_SHM_OK) { fprintf(stderr, "%s: not a compatible wavecue segment (%d)\n", name, rc); return 1; }
  for (int i = 0; i < count; ++i) {
    wavecue_shm_frame f = {0};
    rc = wavecue_shm_read(seg, &f, 100);
    struct timespec now;
    clock_gettime(CLOCK_MONOTONIC, &now);
    const int64_t now_ns = (int64_t)now.tv_sec * 1000000000LL + now.tv_nsec;
    const int64_t age = now_ns - (int64_t)atomic_load_explicit(&seg->heartbeat_mono_ns, memory_order_relaxed);
    const int stale = age > WAVECUE_SHM_STALE_NS ||
                      atomic_load_explicit(&seg->writer_pid, memory_order_relaxed) == 0;
    if (rc == WAVECUE_SHM_OK) {
      printf("frame %llu t=%.3f s  p_WB=(%.2f %.2f %.2f) m  rpy=(%.1f %.1f %.1f) deg  rpm=%.0f  "
             "waves=%llu  safety=%llu%s\n",
             (unsigned long long)f.frame, (double)f.sim_time_ns * 1e-9, f.p_WB_m[0], f.p_WB_m[1],
             f.p_WB_m[2], f.rpy_WB_rad[0] * 57.29578, f.rpy_WB_rad[1] * 57.29578,
             f.rpy_WB_rad[2] * 57.29578, f.engine_rpm, (unsigned long long)f.wave_count,
             (unsigned long long)f.safety_state, stale ? "  STALE (writer gone)" : "");
    } else {
      printf("no frame (%s)%s\n", rc == WAVECUE_SHM_NO_DATA ? "nothing published yet" : "busy",
             stale ? "  STALE (writer gone)" : "");
    }
    fflush(stdout);
    if (i + 1 < count) {
      struct timespec d = {0, 100000000L};
      nanosleep(&d, NULL);
    }
  }
  return 0;
}
