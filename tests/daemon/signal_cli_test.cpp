// SPDX-License-Identifier: Apache-2.0
// `panonav run` and every signal whose default action would end it (signal(7)): each one is
// sent to a running daemon, which must either stop cleanly (the STOP scan the last frame of a
// log of whole lines, the signal named in its log, the documented exit status) or carry on
// (SIGPIPE, SIGTTOU ignored; SIGUSR1 prints the statistics) and stop cleanly on SIGTERM after.
// The list is written here from signal(7), independently of the daemon's own table.
// Also its stderr broken (`panonav run ... 2>&1 | head -1`) or stalled (a pipe nobody reads):
// the daemon keeps sending scans and heartbeats and still stops cleanly.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <ostream>
#include <string>
#include <thread>
#include <vector>

#include "daemon/daemon_process.hpp"

namespace panonav_test {
namespace {

enum class Expect {
  kStop,            // exit 0, "NAME: stopping"
  kStopUnexpected,  // exit 128 + signal, "NAME: stopping"
  kIgnored,         // keeps running
  kStats,           // keeps running, "SIGUSR1: stats ..." on stderr
};

struct Case {
  int sig;
  std::string name;
  Expect expect;
};

std::vector<Case> cases() {
  std::vector<Case> c = {
      {SIGTERM, "SIGTERM", Expect::kStop},
      {SIGINT, "SIGINT", Expect::kStop},
      {SIGHUP, "SIGHUP", Expect::kStop},
      {SIGPIPE, "SIGPIPE", Expect::kIgnored},
      {SIGTTOU, "SIGTTOU", Expect::kIgnored},
      {SIGUSR1, "SIGUSR1", Expect::kStats},
      {SIGQUIT, "SIGQUIT", Expect::kStopUnexpected},
      {SIGALRM, "SIGALRM", Expect::kStopUnexpected},
      {SIGUSR2, "SIGUSR2", Expect::kStopUnexpected},
      {SIGVTALRM, "SIGVTALRM", Expect::kStopUnexpected},
      {SIGPROF, "SIGPROF", Expect::kStopUnexpected},
      {SIGIO, "SIGIO", Expect::kStopUnexpected},
      {SIGXCPU, "SIGXCPU", Expect::kStopUnexpected},
      {SIGXFSZ, "SIGXFSZ", Expect::kStopUnexpected},
      {SIGRTMIN, "SIGRTMIN", Expect::kStopUnexpected},
      {SIGRTMIN + 3, "SIGRTMIN+3", Expect::kStopUnexpected},
      {SIGRTMAX, "SIGRTMAX", Expect::kStopUnexpected},
  };
#ifdef SIGPWR
  c.push_back({SIGPWR, "SIGPWR", Expect::kStopUnexpected});
#endif
#ifdef SIGSTKFLT
  c.push_back({SIGSTKFLT, "SIGSTKFLT", Expect::kStopUnexpected});
#endif
  return c;
}

void PrintTo(const Case& c, std::ostream* os) {
  *os << c.name;
}

class EverySignal : public ::testing::TestWithParam<Case> {};

TEST_P(EverySignal, StopsCleanlyOrCarriesOn) {
  const Case& c = GetParam();
  DaemonRun r = prepare_run("signal_" + std::to_string(c.sig));
  ASSERT_TRUE(spawn_daemon(r));
  ASSERT_TRUE(wait_for_scans(r.log, 3)) << read_text(r.err_path);
  ASSERT_EQ(kill(r.pid, c.sig), 0);
  int expected_exit = 0;
  if (c.expect == Expect::kIgnored || c.expect == Expect::kStats) {
    const std::size_t before = scan_headers(r.log);
    std::this_thread::sleep_for(std::chrono::milliseconds(400));
    EXPECT_TRUE(still_running(r.pid)) << c.name << " stopped it\n" << read_text(r.err_path);
    EXPECT_GT(scan_headers(r.log), before) << c.name << ": scans stopped";
    if (c.expect == Expect::kStats) {
      EXPECT_NE(read_text(r.err_path).find("panonav: SIGUSR1: stats "), std::string::npos)
          << read_text(r.err_path);
    }
    ASSERT_EQ(kill(r.pid, SIGTERM), 0);
  } else if (c.expect == Expect::kStopUnexpected) {
    expected_exit = 128 + c.sig;
  }
  const int status = wait_exit(r.pid);
  const std::string err = read_text(r.err_path);
  ASSERT_NE(status, -1) << c.name << ": did not exit\n" << err;
  ASSERT_TRUE(WIFEXITED(status)) << c.name << " killed it (signal " << WTERMSIG(status) << ")\n"
                                 << err;
  EXPECT_EQ(WEXITSTATUS(status), expected_exit) << err;
  const std::string stopping =
      (c.expect == Expect::kStop || c.expect == Expect::kStopUnexpected ? c.name : "SIGTERM") +
      ": stopping";
  EXPECT_NE(err.find("panonav: " + stopping), std::string::npos) << err;
  expect_log_ends_with_the_stop_scan(r.log);
}

INSTANTIATE_TEST_SUITE_P(DaemonRun, EverySignal, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<Case>& i) {
                           std::string n = i.param.name;
                           for (char& ch : n) ch = ch == '+' ? '_' : ch;
                           return n;
                         });

// Started under nohup (SIGHUP ignored on entry), a hang-up is ignored as nohup asks.
TEST(DaemonRunSignals, NohupKeepsSighupIgnored) {
  DaemonRun r = prepare_run("nohup");
  ASSERT_TRUE(spawn_daemon(r, -1, {"nohup"}));
  ASSERT_TRUE(wait_for_scans(r.log, 3)) << read_text(r.err_path);
  ASSERT_EQ(kill(r.pid, SIGHUP), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_TRUE(still_running(r.pid)) << read_text(r.err_path);
  ASSERT_EQ(kill(r.pid, SIGTERM), 0);
  const int status = wait_exit(r.pid);
  ASSERT_TRUE(status != -1 && WIFEXITED(status)) << read_text(r.err_path);
  EXPECT_EQ(WEXITSTATUS(status), 0);
  expect_log_ends_with_the_stop_scan(r.log);
}

// `panonav run ... 2>&1 | head -1`: the reader of stderr goes away after the first line. The
// next statistics line meets a broken pipe (EPIPE, SIGPIPE): the daemon must carry on.
TEST(DaemonRunSignals, StderrReaderGoneAfterTheFirstLine) {
  DaemonRun r = prepare_run("head1", "0.05");
  int p[2];
  ASSERT_EQ(pipe2(p, O_CLOEXEC), 0);
  ASSERT_TRUE(spawn_daemon(r, p[1]));
  close(p[1]);
  std::string first;
  for (char ch = 0; read(p[0], &ch, 1) == 1 && ch != '\n';) first += ch;
  close(p[0]);
  EXPECT_EQ(first.rfind("panonav: ", 0), 0u) << first;
  ASSERT_TRUE(wait_for_scans(r.log, 3));
  const std::size_t before = scan_headers(r.log);
  std::this_thread::sleep_for(std::chrono::milliseconds(600));  // a dozen statistics lines
  EXPECT_TRUE(still_running(r.pid)) << "a broken stderr stopped the daemon";
  EXPECT_GT(scan_headers(r.log), before + 5) << "the log stopped growing";
  ASSERT_EQ(kill(r.pid, SIGTERM), 0);
  const int status = wait_exit(r.pid);
  ASSERT_NE(status, -1) << "did not exit";
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 0);
  expect_log_ends_with_the_stop_scan(r.log);
}

// stderr a pipe that nobody reads (a paused `| less`, a stuck journal): once it is full every
// write would block. Heartbeats come from the thread that writes the statistics lines, and
// must keep their rate; SIGTERM must still stop the daemon with the STOP scan.
TEST(DaemonRunSignals, StalledStderrDoesNotSlowTheControlLoop) {
  DaemonRun r = prepare_run("stalled", "0.01");
  int p[2];
  ASSERT_EQ(pipe2(p, O_CLOEXEC), 0);
  fcntl(p[1], F_SETPIPE_SZ, 4096);  // full after a dozen lines
  ASSERT_TRUE(spawn_daemon(r, p[1]));
  close(p[1]);
  ASSERT_TRUE(wait_for_scans(r.log, 3));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the pipe is full by now
  const std::uint32_t status_id = PANONAV_CAN_DEFAULT_BASE_ID + PANONAV_CAN_MSG_STATUS;
  const std::size_t hb0 = count_id(r.log, status_id);
  const std::size_t scans0 = scan_headers(r.log);
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  const std::size_t hb = count_id(r.log, status_id) - hb0;
  EXPECT_GE(hb, 10u) << "heartbeats at 20 Hz over 1 s (none once the writer blocked)";
  EXPECT_GT(scan_headers(r.log), scans0 + 5);
  ASSERT_EQ(kill(r.pid, SIGTERM), 0);
  const auto t0 = std::chrono::steady_clock::now();
  const int status = wait_exit(r.pid, std::chrono::seconds(10));
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5));
  close(p[0]);
  ASSERT_NE(status, -1) << "did not exit with its stderr stalled";
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 0);
  expect_log_ends_with_the_stop_scan(r.log);
}

// Whatever kills it, the log holds whole lines only: each frame is on disk once sent (before,
// a 4 KiB stdio buffer was cut mid-line and about 100 lines were lost).
TEST(DaemonRunSignals, SigkillLeavesOnlyWholeLines) {
  DaemonRun r = prepare_run("sigkill");
  ASSERT_TRUE(spawn_daemon(r));
  ASSERT_TRUE(wait_for_scans(r.log, 5));
  ASSERT_EQ(kill(r.pid, SIGKILL), 0);
  wait_exit(r.pid);
  const std::string text = read_text(r.log);
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n');
  int bad = 0;
  const auto frames = log_frames(r.log, &bad);
  EXPECT_EQ(bad, 0);
  EXPECT_GE(frames.size(), 5u);
}

}  // namespace
}  // namespace panonav_test
