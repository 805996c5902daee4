// HIL bad input: a missing interface, an interface that is not CAN, a down interface, an FD
// requirement on a classical interface, and permission denied each end in ONE message that
// names the interface and says what to do; at the tool level, that line and a non-zero exit.
#include <gtest/gtest.h>
#include <linux/audit.h>
#include <linux/filter.h>
#include <linux/seccomp.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstddef>

#include "support.hpp"
#include "wavecue/can/socket.hpp"

#ifndef WAVECUE_CAN_PROBE
#error "WAVECUE_CAN_PROBE (path of wavecue-can-probe) must be defined by CMake"
#endif

namespace wavecue::can {
namespace {

bool one_line(const std::string& s) { return !s.empty() && s.find('\n') == std::string::npos; }

TEST(CanOpenErrors, MissingInterface) {
  OpenResult r = CanSocket::open_result("vcan9");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error, OpenError::no_such_interface);
  EXPECT_TRUE(one_line(r.message)) << r.message;
  EXPECT_NE(r.message.find("'vcan9'"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("ip link add dev vcan9 type vcan"), std::string::npos) << r.message;
  EXPECT_THROW(CanSocket::open("vcan9"), CanOpenError);
  EXPECT_EQ(CanSocket::open_result("a_name_far_too_long_for_linux").error,
            OpenError::no_such_interface);
}

TEST(CanOpenErrors, InterfaceThatIsNotCan) {
  OpenResult r = CanSocket::open_result("lo");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error, OpenError::not_can);
  EXPECT_TRUE(one_line(r.message));
  EXPECT_NE(r.message.find("'lo' is not a CAN interface"), std::string::npos) << r.message;
}

TEST(CanOpenErrors, DownInterfaceAndFdRequiredOnAClassicalOne) {
  ASSERT_EQ(hil::sh("ip link set vcan1 down"), 0);
  OpenResult r = CanSocket::open_result("vcan1");
  EXPECT_EQ(r.error, OpenError::interface_down);
  EXPECT_NE(r.message.find("ip link set vcan1 up"), std::string::npos) << r.message;
  Options anyway;
  anyway.require_up = false;
  EXPECT_TRUE(CanSocket::open_result("vcan1", anyway));
  ASSERT_EQ(hil::sh("ip link set vcan1 mtu 16 && ip link set vcan1 up"), 0);
  Options fd;
  fd.fd = FdMode::required;
  r = CanSocket::open_result("vcan1", fd);
  EXPECT_EQ(r.error, OpenError::fd_not_supported);
  EXPECT_NE(r.message.find("mtu 72"), std::string::npos) << r.message;
  OpenResult a = CanSocket::open_result("vcan1");  // FdMode::auto_ falls back to classical
  ASSERT_TRUE(a);
  EXPECT_FALSE(a.socket->fd_enabled());
  ASSERT_EQ(hil::sh("ip link set vcan1 down && ip link set vcan1 mtu 72 && ip link set vcan1 up"), 0);
}

TEST(CanOpenErrors, BadOptions) {
  Options o;
  o.max_batch = 0;
  EXPECT_EQ(CanSocket::open_result("vcan0", o).error, OpenError::bad_options);
  Options f;
  f.filters = {Filter::exact(0x800)};
  EXPECT_EQ(CanSocket::open_result("vcan0", f).error, OpenError::bad_options);
}

// Permission denied, for real: a seccomp filter (the kernel mechanism container runtimes and
// systemd sandboxes use) makes socket(AF_CAN, ...) fail with EPERM in a child process.
TEST(CanOpenErrors, PermissionDenied) {
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    sock_filter prog[] = {
        BPF_STMT(BPF_LD | BPF_W | BPF_ABS, offsetof(seccomp_data, nr)),
        BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, SYS_socket, 0, 3),
        BPF_STMT(BPF_LD | BPF_W | BPF_ABS, offsetof(seccomp_data, args[0])),
        BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, AF_CAN, 0, 1),
        BPF_STMT(BPF_RET | BPF_K, SECCOMP_RET_ERRNO | (EPERM & SECCOMP_RET_DATA)),
        BPF_STMT(BPF_RET | BPF_K, SECCOMP_RET_ALLOW),
    };
    sock_fprog fprog{static_cast<unsigned short>(std::size(prog)), prog};
    if (prctl(PR_SET_NO_NEW_PRIVS, 1, 0, 0, 0) != 0) _exit(10);
    if (prctl(PR_SET_SECCOMP, SECCOMP_MODE_FILTER, &fprog) != 0) _exit(11);
    OpenResult r = CanSocket::open_result("vcan0");
    if (r) _exit(12);
    if (r.error != OpenError::permission_denied) _exit(13);
    if (r.message.find("permission denied opening CAN interface 'vcan0'") != 0) _exit(14);
    if (r.message.find('\n') != std::string::npos) _exit(15);
    std::fprintf(stderr, "[info] %s\n", r.message.c_str());
    _exit(0);
  }
  int st = 0;
  ASSERT_EQ(waitpid(pid, &st, 0), pid);
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 0) << "10/11: seccomp unavailable, 12: opened anyway, 13: wrong "
                                   "error, 14/15: wrong message";
}

TEST(CanOpenErrors, ToolLevelOneLineAndNonZeroExit) {
  const std::string probe = WAVECUE_CAN_PROBE;
  int st = 0;
  std::string out = hil::sh_out(probe + " vcan0 --fd 2>&1", &st);
  EXPECT_EQ(st, 0) << out;
  EXPECT_NE(out.find("\"interface\":\"vcan0\""), std::string::npos) << out;
  EXPECT_NE(out.find("\"fd\":true"), std::string::npos) << out;
  for (const char* bad : {"vcan9", "lo"}) {
    SCOPED_TRACE(bad);
    out = hil::sh_out(probe + " " + bad + " 2>&1 >/dev/null", &st);
    EXPECT_EQ(st, 2);
    ASSERT_FALSE(out.empty());
    EXPECT_EQ(out.find('\n'), out.size() - 1) << "exactly one line: " << out;
    EXPECT_NE(out.find(std::string("'") + bad + "'"), std::string::npos) << out;
  }
}

}  // namespace
}  // namespace wavecue::can
