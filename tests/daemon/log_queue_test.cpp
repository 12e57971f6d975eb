// SPDX-License-Identifier: Apache-2.0
// The daemon's log writer: lines reach the stream in order with their prefix, a caller never
// waits on a stream that does not take them (a full pipe), a reader that went away (EPIPE) is
// counted and never ends the process, and closing gives up on a stalled stream in bounded time.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <string>

#include "app/log_queue.hpp"

namespace panonav::app {
namespace {

std::string drain(int fd) {
  std::string out;
  char buf[4096];
  for (ssize_t n; (n = read(fd, buf, sizeof buf)) > 0;) out.append(buf, static_cast<size_t>(n));
  return out;
}

TEST(DaemonLogQueue, LinesArriveInOrderWithThePrefix) {
  int p[2];
  ASSERT_EQ(pipe(p), 0);
  {
    LogQueue log(p[1], "panonav: ");
    ASSERT_TRUE(log.start().is_ok());
    log.post("one");
    log.post("two");
    log.post("three");
    EXPECT_TRUE(log.close(std::chrono::seconds(2)));
    EXPECT_EQ(log.dropped(), 0u);
    EXPECT_EQ(log.failed_writes(), 0u);
  }
  close(p[1]);
  EXPECT_EQ(drain(p[0]), "panonav: one\npanonav: two\npanonav: three\n");
  close(p[0]);
}

TEST(DaemonLogQueue, LongLinesAreCut) {
  int p[2];
  ASSERT_EQ(pipe(p), 0);
  {
    LogQueue log(p[1], "p: ");
    ASSERT_TRUE(log.start().is_ok());
    log.post(std::string(5000, 'x').c_str());
    EXPECT_TRUE(log.close(std::chrono::seconds(2)));
  }
  close(p[1]);
  const std::string out = drain(p[0]);
  close(p[0]);
  ASSERT_EQ(out.size(), LogQueue::kLineBytes);
  EXPECT_EQ(out.rfind("p: xxx", 0), 0u);
  EXPECT_EQ(out.back(), '\n');
}

// A pipe nobody reads: post() must return at once however full it is; the lines that do not
// fit are dropped and counted, and close() gives up after its patience.
TEST(DaemonLogQueue, PostNeverWaitsOnAStalledStream) {
  int p[2];
  ASSERT_EQ(pipe(p), 0);
  fcntl(p[1], F_SETPIPE_SZ, 4096);
  LogQueue log(p[1], "panonav: ");
  ASSERT_TRUE(log.start().is_ok());
  const std::string line(300, 's');
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < 5000; ++i) log.post(line.c_str());
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::milliseconds(500));
  EXPECT_GT(log.dropped(), 4000u);
  const auto t1 = std::chrono::steady_clock::now();
  EXPECT_FALSE(log.close(std::chrono::milliseconds(200)));
  EXPECT_LT(std::chrono::steady_clock::now() - t1, std::chrono::seconds(2));
  close(p[0]);
  close(p[1]);
}

// The reader went away (`| head -1`): every write fails with EPIPE. The queue's own thread
// blocks SIGPIPE, so this holds whatever the process does with it (gtest leaves it default).
TEST(DaemonLogQueue, BrokenPipeIsCountedNotFatal) {
  int p[2];
  ASSERT_EQ(pipe(p), 0);
  close(p[0]);
  {
    LogQueue log(p[1], "panonav: ");
    ASSERT_TRUE(log.start().is_ok());
    for (int i = 0; i < 10; ++i) log.post("nobody reads this");
    EXPECT_TRUE(log.close(std::chrono::seconds(2)));
    EXPECT_EQ(log.failed_writes(), 10u);
  }
  close(p[1]);
}

// Lines dropped while the stream was stalled are reported once it takes lines again.
TEST(DaemonLogQueue, DroppedLinesAreReported) {
  int p[2];
  ASSERT_EQ(pipe(p), 0);
  fcntl(p[1], F_SETPIPE_SZ, 4096);
  LogQueue log(p[1], "p: ");
  ASSERT_TRUE(log.start().is_ok());
  const std::string line(300, 'd');
  for (int i = 0; i < 500; ++i) log.post(line.c_str());
  const std::uint64_t dropped = log.dropped();
  ASSERT_GT(dropped, 0u);
  std::string out;
  const int flags = fcntl(p[0], F_GETFL);
  fcntl(p[0], F_SETFL, flags | O_NONBLOCK);
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (out.find("log lines dropped") == std::string::npos &&
         std::chrono::steady_clock::now() < until) {
    char buf[4096];
    const ssize_t n = read(p[0], buf, sizeof buf);
    if (n > 0) out.append(buf, static_cast<size_t>(n));
  }
  EXPECT_NE(out.find("p: (" + std::to_string(dropped) + " log lines dropped"), std::string::npos);
  EXPECT_TRUE(log.close(std::chrono::seconds(2)));
  close(p[0]);
  close(p[1]);
}

}  // namespace
}  // namespace panonav::app
