#include "wavecue/shm/shm.hpp"

#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>

#include "alloc_counter.hpp"

namespace wavecue::shm {
namespace {

time_ns now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<time_ns>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
}

std::string unique_name(const char* tag) {
  return "/wavecue-test-" + std::string(tag) + "-" + std::to_string(getpid());
}

// Fills every double/int of the frame from k so that a torn copy is detectable.
Frame frame_of(std::uint64_t k) {
  Frame f{};
  f.sim_time_ns = static_cast<std::int64_t>(k);
  f.physics_step = k;
  for (auto& x : f.p_WB_m) x = static_cast<double>(k);
  for (auto& x : f.leg_length_m) x = static_cast<double>(k);
  f.engine_rpm = static_cast<double>(k);
  f.sea_generation = 1;
  f.wave_count = 3;
  for (int i = 0; i < 3; ++i) f.waves[i].amplitude_m = 0.1 * (i + 1);
  return f;
}
bool consistent(const Frame& f) {
  const auto k = static_cast<double>(f.physics_step);
  bool ok = f.sim_time_ns == static_cast<std::int64_t>(f.physics_step) && f.engine_rpm == k;
  for (auto x : f.p_WB_m) ok &= x == k;
  for (auto x : f.leg_length_m) ok &= x == k;
  return ok;
}

TEST(Shm, NameValidation) {
  EXPECT_TRUE(valid_name("/wavecue"));
  EXPECT_FALSE(valid_name("wavecue"));
  EXPECT_FALSE(valid_name("/a/b"));
  EXPECT_FALSE(valid_name("/"));
  EXPECT_THROW(Publisher("bad", now_ns()), std::runtime_error);
}

TEST(Shm, CreateMode0640PublishAndRead) {
  const auto name = unique_name("rw");
  Publisher pub(name, now_ns());
  struct stat st {};
  ASSERT_EQ(stat(("/dev/shm" + name).c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0640u);
  EXPECT_EQ(static_cast<std::size_t>(st.st_size), sizeof(Segment));

  std::string err;
  auto r = Reader::open(name, &err);
  ASSERT_TRUE(r) << err;
  Frame f{};
  EXPECT_EQ(r->read(f), ReadResult::kNoData);
  pub.publish(frame_of(42), now_ns());
  ASSERT_EQ(r->read(f), ReadResult::kOk);
  EXPECT_TRUE(consistent(f));
  EXPECT_EQ(f.frame, 1u);
  EXPECT_EQ(f.physics_step, 42u);
  EXPECT_DOUBLE_EQ(f.waves[2].amplitude_m, 0.30000000000000004);
  // Waves are only rewritten when the generation changes, but stay readable.
  Frame g = frame_of(43);
  g.waves[2].amplitude_m = 99.0;  // same generation: ignored by design
  pub.publish(g, now_ns());
  ASSERT_EQ(r->read(f), ReadResult::kOk);
  EXPECT_EQ(f.physics_step, 43u);
  EXPECT_DOUBLE_EQ(f.waves[2].amplitude_m, 0.30000000000000004);
  g.sea_generation = 2;
  pub.publish(g, now_ns());
  ASSERT_EQ(r->read(f), ReadResult::kOk);
  EXPECT_DOUBLE_EQ(f.waves[2].amplitude_m, 99.0);
  EXPECT_FALSE(r->liveness(now_ns()).stale);
}

TEST(Shm, ReaderMappingIsReadOnly) {
  const auto name = unique_name("ro");
  Publisher pub(name, now_ns());
  std::string err;
  auto r = Reader::open(name, &err);
  ASSERT_TRUE(r);
  // A write through the reader's mapping must fault: run it in a child and expect SIGSEGV.
  const pid_t pid = fork();
  if (pid == 0) {
    auto* p = const_cast<Segment*>(r->segment());
    p->seq.store(1);  // would wedge every reader if it were possible
    _exit(0);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(WTERMSIG(status), SIGSEGV);
  pub.publish(frame_of(1), now_ns());
  Frame f{};
  EXPECT_EQ(r->read(f), ReadResult::kOk);
}

TEST(Shm, SecondWriterRefusedWhileFirstAlive) {
  const auto name = unique_name("two");
  Publisher pub(name, now_ns());
  pub.publish(frame_of(1), now_ns());
  // Same process pid is treated as "ours"; simulate another live writer with a child.
  const pid_t pid = fork();
  if (pid == 0) {
    try {
      Publisher second(name, now_ns());
      _exit(3);  // must not get here
    } catch (const std::runtime_error& e) {
      _exit(std::string(e.what()).find("in use by a running controller") != std::string::npos ? 0 : 4);
    }
  }
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
}

TEST(Shm, StaleSegmentFromDeadWriterIsReplaced) {
  const auto name = unique_name("stale");
  // A child creates and publishes, then is SIGKILLed: its segment stays behind.
  int pipefd[2];
  ASSERT_EQ(pipe(pipefd), 0);
  const pid_t pid = fork();
  if (pid == 0) {
    Publisher pub(name, now_ns());
    pub.publish(frame_of(7), now_ns());
    char c = 'x';
    (void)!write(pipefd[1], &c, 1);
    for (;;) pause();
  }
  char c = 0;
  ASSERT_EQ(read(pipefd[0], &c, 1), 1);
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  std::string err;
  {
    auto r = Reader::open(name, &err);
    ASSERT_TRUE(r) << err;
    const auto l = r->liveness(now_ns());
    EXPECT_TRUE(l.stale);
    EXPECT_FALSE(l.pid_alive);
  }
  Publisher pub(name, now_ns());
  EXPECT_NE(pub.stale_note().find("stale segment"), std::string::npos) << pub.stale_note();
  EXPECT_NE(pub.stale_note().find("is dead"), std::string::npos);
}

TEST(Shm, ForeignSegmentIsNotTouched) {
  const auto name = unique_name("foreign");
  const int fd = shm_open(name.c_str(), O_CREAT | O_EXCL | O_RDWR, 0600);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(ftruncate(fd, 100000), 0);
  close(fd);
  try {
    Publisher pub(name, now_ns());
    ADD_FAILURE() << "a foreign segment was taken over";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not a wavecue segment"), std::string::npos) << e.what();
  }
  shm_unlink(name.c_str());
}

TEST(Shm, CleanExitShowsWriterGone) {
  const auto name = unique_name("gone");
  auto pub = std::make_unique<Publisher>(name, now_ns());
  pub->publish(frame_of(1), now_ns());
  std::string err;
  auto r = Reader::open(name, &err);
  ASSERT_TRUE(r);
  EXPECT_FALSE(r->liveness(now_ns()).stale);
  pub.reset();  // unlinks; our mapping stays valid
  const auto l = r->liveness(now_ns());
  EXPECT_TRUE(l.stale);
  EXPECT_EQ(l.writer_pid, 0u);
  EXPECT_FALSE(Reader::open(name, &err));
  EXPECT_NE(err.find("is the controller running"), std::string::npos);
}

// Two reader threads against a publisher thread through the real mapping: never torn.
TEST(Shm, NoTornReadsUnderStress) {
  const auto name = unique_name("stress");
  Publisher pub(name, now_ns());
  pub.publish(frame_of(0), now_ns());
  std::atomic<bool> stop{false};
  std::atomic<std::uint64_t> ok{0}, torn{0};
  auto reader = [&] {
    std::string err;
    auto r = Reader::open(name, &err);
    if (!r) { torn.fetch_add(1000000); return; }
    Frame f{};
    while (!stop.load(std::memory_order_relaxed)) {
      if (r->read(f, 1000) != ReadResult::kOk) continue;
      if (!consistent(f)) torn.fetch_add(1);
      ok.fetch_add(1);
    }
  };
  std::thread a(reader), b(reader);
  for (std::uint64_t k = 1; k <= 300'000; ++k) pub.publish(frame_of(k), now_ns());
  stop.store(true);
  a.join();
  b.join();
  EXPECT_EQ(torn.load(), 0u);
  EXPECT_GT(ok.load(), 100u);
}

// A reader process SIGKILLed in the middle of reads changes nothing for the writer.
TEST(Shm, ReaderKilledMidReadChangesNothing) {
  const auto name = unique_name("kill");
  Publisher pub(name, now_ns());
  pub.publish(frame_of(0), now_ns());
  for (int round = 0; round < 5; ++round) {
    const pid_t pid = fork();
    if (pid == 0) {
      std::string err;
      auto r = Reader::open(name, &err);
      Frame f{};
      for (;;) (void)r->read(f, 1000);  // reading in a tight loop until killed
    }
    // Publish while the child reads, then kill it at an arbitrary moment.
    for (std::uint64_t k = 1; k <= 20'000; ++k) pub.publish(frame_of(k), now_ns());
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
  }
  // The writer's sequence is even (not wedged), and a new reader gets the newest frame.
  std::string err;
  auto r = Reader::open(name, &err);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->segment()->seq.load() % 2, 0u);
  pub.publish(frame_of(123456), now_ns());
  Frame f{};
  ASSERT_EQ(r->read(f, 0), ReadResult::kOk);  // first try: nobody is in the way
  EXPECT_EQ(f.physics_step, 123456u);
  EXPECT_TRUE(consistent(f));
}

TEST(Shm, PublishDoesNotAllocate) {
  const auto name = unique_name("alloc");
  Publisher pub(name, now_ns());
  Frame f = frame_of(1);
  test::AllocationCounter c;
  for (int i = 0; i < 10000; ++i) {
    f.physics_step = static_cast<std::uint64_t>(i);
    pub.publish(f, static_cast<time_ns>(i));
  }
  EXPECT_EQ(c.allocations(), 0u);
}

TEST(Shm, PlainCExampleReaderReadsTheSegment) {
  const auto name = unique_name("c");
  Publisher pub(name, now_ns());
  Frame f = frame_of(5);
  f.engine_rpm = 4321.0;
  pub.publish(f, now_ns());
  const std::string cmd = std::string(WAVECUE_SHM_EXAMPLE_READER) + " " + name + " 1";
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  char buf[512] = {};
  const std::size_t n = fread(buf, 1, sizeof buf - 1, p);
  EXPECT_EQ(pclose(p), 0);
  const std::string out(buf, n);
  EXPECT_NE(out.find("frame 1 "), std::string::npos) << out;
  EXPECT_NE(out.find("rpm=4321"), std::string::npos) << out;
  EXPECT_EQ(out.find("STALE"), std::string::npos) << out;
}

}  // namespace
}  // namespace wavecue::shm
