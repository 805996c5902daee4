#include "wavecue/rt/console.hpp"

#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <atomic>

namespace wavecue::rt {
namespace {

std::string sock_path(const char* tag) {
  return "/tmp/wavecue-test-" + std::string(tag) + "-" + std::to_string(getpid()) + ".sock";
}

TEST(Console, RequestReplyAndMode) {
  const auto path = sock_path("rr");
  ConsoleServer s;
  std::atomic<int> calls{0};
  s.start(path, 0660, [&](const std::string& line) {
    ++calls;
    return std::string("{\"ok\":true,\"echo\":\"") + line + "\"}";
  });
  struct stat st {};
  ASSERT_EQ(lstat(path.c_str(), &st), 0);
  EXPECT_TRUE(S_ISSOCK(st.st_mode));
  EXPECT_EQ(st.st_mode & 0777, 0660u);
  EXPECT_EQ(console_request(path, "status"), "{\"ok\":true,\"echo\":\"status\"}");
  EXPECT_EQ(console_request(path, "set a=b"), "{\"ok\":true,\"echo\":\"set a=b\"}");
  EXPECT_EQ(calls.load(), 2);
  s.stop();
  EXPECT_NE(lstat(path.c_str(), &st), 0);  // removed on stop
}

TEST(Console, NoControllerIsAClearError) {
  try {
    console_request(sock_path("none"), "status");
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no controller"), std::string::npos) << e.what();
  }
}

TEST(Console, SecondServerRefusedWhileFirstLives) {
  const auto path = sock_path("two");
  ConsoleServer a, b;
  a.start(path, 0660, [](const std::string&) { return std::string("{}"); });
  try {
    b.start(path, 0660, [](const std::string&) { return std::string("{}"); });
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("running controller"), std::string::npos) << e.what();
  }
}

TEST(Console, StaleSocketFileIsReplacedButOtherFilesAreNot) {
  const auto path = sock_path("stale");
  {  // a socket file nobody listens on (controller died)
    const int fd = socket(AF_UNIX, SOCK_STREAM, 0);
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    std::snprintf(a.sun_path, sizeof a.sun_path, "%s", path.c_str());
    ASSERT_EQ(bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
    close(fd);
  }
  ConsoleServer s;
  s.start(path, 0660, [](const std::string&) { return std::string("{\"ok\":true}"); });
  EXPECT_EQ(console_request(path, "x"), "{\"ok\":true}");
  s.stop();
  const auto file = sock_path("file");
  FILE* f = std::fopen(file.c_str(), "w");
  std::fclose(f);
  ConsoleServer t;
  EXPECT_THROW(t.start(file, 0660, [](const std::string&) { return std::string(); }), std::runtime_error);
  unlink(file.c_str());
}

TEST(Console, OverlongLineRefusedWithoutCallingTheHandler) {
  const auto path = sock_path("long");
  ConsoleServer s;
  std::atomic<int> calls{0};
  s.start(path, 0660, [&](const std::string&) { ++calls; return std::string("{\"ok\":true}"); });
  const std::string reply = console_request(path, std::string(5000, 'x'));
  EXPECT_NE(reply.find("\"ok\":false"), std::string::npos) << reply;
  EXPECT_EQ(calls.load(), 0);
}

}  // namespace
}  // namespace wavecue::rt
