// SPDX-License-Identifier: Apache-2.0
// `panonav run` as a child process for the tests that signal it or break its streams: a run
// folder (the sample scenes looping through a replay camera, the log CAN backend), the spawn
// with stderr where the test wants it, waits that never hang the suite (a daemon that does not
// exit in time is killed and the test fails), and the checks on what the CAN log holds.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include "can/can_log_bus.hpp"
#include "daemon/can_log_reader.hpp"
#include "daemon/test_bus.hpp"
#include "daemon/test_scenes.hpp"

extern char** environ;

namespace panonav_test {

inline const std::string kDaemonBin = PANONAV_CLI_PATH;

struct DaemonRun {
  std::string dir;
  std::string config;
  std::string log;       // can.log
  std::string err_path;  // stderr, when the test does not give its own
  pid_t pid = -1;
};

inline std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A run folder under /tmp with the scenes, run.yaml (`extra` appended to it) and no log yet.
inline DaemonRun prepare_run(const std::string& name, const std::string& stats_period = "0.2",
                             const std::string& extra = "") {
  DaemonRun r;
  r.dir = (std::filesystem::temp_directory_path() / ("panonav_daemon_proc_" + name)).string();
  std::filesystem::remove_all(r.dir);
  std::filesystem::create_directories(r.dir + "/frames");
  for (int i = 0; i < kSceneCount; ++i) {
    const std::filesystem::path src = scene_path(i, "_rgb.png");
    std::filesystem::copy_file(src, r.dir + "/frames/" + src.filename().string());
  }
  r.log = r.dir + "/can.log";
  r.config = r.dir + "/run.yaml";
  r.err_path = r.dir + "/stderr.txt";
  std::ofstream(r.config) << "camera: {backend: replay, device: " << r.dir
                          << "/frames, loop: true, fps: 30}\n"
                          << "model: {path: " << kTinyModel << ", threads: 1}\n"
                          << "can: {backend: log, log_path: " << r.log << ", status_hz: 20}\n"
                          << "logging: {stats_period_s: " << stats_period << "}\n"
                          << extra;
  return r;
}

// Starts the daemon; stderr goes to `stderr_fd` when given (closed in the child only), else
// to r.err_path. `prefix` runs it under another program (e.g. {"nohup"}).
inline bool spawn_daemon(DaemonRun& r, int stderr_fd = -1,
                         const std::vector<std::string>& prefix = {}) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  if (stderr_fd >= 0) {
    posix_spawn_file_actions_adddup2(&fa, stderr_fd, 2);
  } else {
    posix_spawn_file_actions_addopen(&fa, 2, r.err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                     0644);
  }
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  std::vector<std::string> args = prefix;
  for (const char* a : {kDaemonBin.c_str(), "run", "--config", r.config.c_str()}) {
    args.emplace_back(a);
  }
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  // The child starts with the default signal mask and dispositions, whatever the test runner's.
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none, all;
  sigemptyset(&none);
  sigfillset(&all);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setsigdefault(&attr, &all);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  const int rc = posix_spawnp(&r.pid, argv[0], &fa, &attr, argv.data(), environ);
  posix_spawnattr_destroy(&attr);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) r.pid = -1;
  return rc == 0;
}

inline std::vector<panonav::CanFrame> log_frames(const std::string& path, int* bad) {
  return read_candump_log(path, bad);
}

// Scan headers (base + 1) and heartbeats (base + 0) in the log so far.
inline std::size_t count_id(const std::string& log, std::uint32_t id) {
  int bad = 0;
  std::size_t n = 0;
  for (const panonav::CanFrame& f : log_frames(log, &bad)) n += f.id == id ? 1 : 0;
  return n;
}
inline std::size_t scan_headers(const std::string& log) {
  return count_id(log, PANONAV_CAN_DEFAULT_BASE_ID + PANONAV_CAN_MSG_SCAN_HEADER);
}

inline bool wait_for_scans(const std::string& log, std::size_t n,
                           std::chrono::seconds limit = std::chrono::seconds(60)) {
  const auto until = std::chrono::steady_clock::now() + limit;
  while (scan_headers(log) < n) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

inline bool still_running(pid_t pid) {
  int status = 0;
  return waitpid(pid, &status, WNOHANG) == 0;
}

// The wait status once it exits, or -1 when it had to be killed after `limit`.
inline int wait_exit(pid_t pid, std::chrono::milliseconds limit = std::chrono::seconds(20)) {
  const auto until = std::chrono::steady_clock::now() + limit;
  for (;;) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) return status;
    if (std::chrono::steady_clock::now() > until) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

// What a stopped daemon's log must be: whole lines only (the file ends with a newline and
// every line parses), every frame accepted by the firmware's receiver, scans sent, and the
// last frame of the file the one that completes the STOP scan (nothing torn or sent after it).
inline void expect_log_ends_with_the_stop_scan(const std::string& log) {
  const std::string text = read_text(log);
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n') << "torn last line";
  int bad = 0;
  const std::vector<panonav::CanFrame> frames = log_frames(log, &bad);
  EXPECT_EQ(bad, 0) << "lines that are not whole candump frames";
  panonav_can_rx rx;
  panonav_can_rx_init(&rx, PANONAV_CAN_DEFAULT_BASE_ID, 1000);
  std::size_t scans = 0, stops = 0, rejected = 0;
  std::size_t last_scan_frame = frames.size();
  bool last_is_stop = false;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const panonav_can_frame cf = panonav::from_can_frame(frames[i]);
    panonav_can_status st{};
    const int rc = panonav_can_rx_feed(&rx, &cf, 0, &st);
    if (rc == PANONAV_CAN_RX_SCAN) {
      ++scans;
      last_scan_frame = i;
      last_is_stop = is_stop(rx.scan);
      stops += last_is_stop ? 1 : 0;
    } else if (rc < 0) {
      ++rejected;
    }
  }
  EXPECT_EQ(rejected, 0u);
  EXPECT_GE(scans, 3u);
  EXPECT_EQ(stops, 1u) << "one STOP scan";
  EXPECT_TRUE(last_is_stop) << "the last scan is the STOP scan";
  EXPECT_EQ(last_scan_frame + 1, frames.size())
      << "the last frame of the log is the last one of the STOP scan";
}

}  // namespace panonav_test
