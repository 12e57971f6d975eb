// SPDX-License-Identifier: Apache-2.0
// The real-time settings fail with a message naming the key and what was refused. Each case
// runs in a forked child that first gives up the capabilities and limits a robot's unit would
// grant (CAP_SYS_NICE, CAP_IPC_LOCK, RLIMIT_RTPRIO, RLIMIT_MEMLOCK), so the test process itself
// never changes its scheduling or locks memory, whoever runs it.
#include <gtest/gtest.h>

#include <linux/capability.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <string>

#include "app/realtime.hpp"

namespace panonav::app {
namespace {

void drop_privileges() {
  __user_cap_header_struct head{_LINUX_CAPABILITY_VERSION_3, 0};
  __user_cap_data_struct data[2]{};
  if (syscall(SYS_capget, &head, data) == 0) {
    for (int cap : {CAP_SYS_NICE, CAP_IPC_LOCK}) {
      data[cap / 32].effective &= ~(1u << (cap % 32));
      data[cap / 32].permitted &= ~(1u << (cap % 32));
    }
    (void)syscall(SYS_capset, &head, data);
  }
  const rlimit none{0, 0};
  setrlimit(RLIMIT_RTPRIO, &none);
  const rlimit small{64 * 1024, 64 * 1024};
  setrlimit(RLIMIT_MEMLOCK, &small);
}

// The message apply_realtime gives in an unprivileged child ("" when it succeeded).
std::string message_in_child(const RealtimeConfig& config) {
  int fds[2];
  if (pipe(fds) != 0) return "pipe failed";
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    drop_privileges();
    const Status s = apply_realtime(config);
    const std::string m = s.is_ok() ? "" : s.message();
    (void)!write(fds[1], m.data(), m.size());
    _exit(0);
  }
  close(fds[1]);
  std::string out;
  char buf[512];
  for (ssize_t n; (n = read(fds[0], buf, sizeof buf)) > 0;)
    out.append(buf, static_cast<std::size_t>(n));
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  return out;
}

TEST(Realtime, NothingAskedIsNothingDone) {
  EXPECT_TRUE(apply_realtime(RealtimeConfig{}).is_ok());
}

TEST(Realtime, SchedFifoRefusedNamesTheKeyAndTheRemedy) {
  RealtimeConfig c;
  c.sched_fifo_priority = 50;
  const std::string m = message_in_child(c);
  EXPECT_EQ(m.rfind("realtime.sched_fifo_priority: SCHED_FIFO at priority 50 refused: ", 0), 0u)
      << m;
  EXPECT_NE(m.find("not permitted"), std::string::npos) << m;
  EXPECT_NE(m.find("CAP_SYS_NICE"), std::string::npos) << m;
}

TEST(Realtime, MlockallRefusedNamesTheKeyAndTheRemedy) {
#if defined(__SANITIZE_ADDRESS__)
  // AddressSanitizer replaces mlockall with a stub that locks nothing and returns 0, so the
  // refusal this test provokes cannot happen in that build; the plain builds run it.
  GTEST_SKIP() << "mlockall is a no-op under AddressSanitizer";
#endif
  RealtimeConfig c;
  c.mlockall = true;
  const std::string m = message_in_child(c);
  EXPECT_EQ(m.rfind("realtime.mlockall: mlockall(MCL_CURRENT | MCL_FUTURE) refused: ", 0), 0u) << m;
  EXPECT_NE(m.find("LimitMEMLOCK"), std::string::npos) << m;
}

TEST(Realtime, AffinityToAMissingCpuNamesTheKey) {
  RealtimeConfig c;
  c.cpu_affinity = {1023};  // no machine this runs on has 1024 CPUs online
  const std::string m = message_in_child(c);
  EXPECT_EQ(m.rfind("realtime.cpu_affinity: sched_setaffinity refused: ", 0), 0u) << m;
}

}  // namespace
}  // namespace panonav::app
