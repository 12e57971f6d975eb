// SPDX-License-Identifier: Apache-2.0
// The daemon's log lines, written to a file descriptor (stderr: the journal under systemd) by a
// thread of their own, so that the threads that log never wait on the stream. The heartbeat
// timer writes the statistics lines and the capture thread its errors: a terminal paused with
// ^S, a `| less` nobody scrolls or a stuck journal would otherwise stop the heartbeats. When the
// stream does not take lines the queue fills and further lines are dropped, counted and
// reported once it takes lines again; a reader that went away (`| head -1`) makes each write
// fail with EPIPE, counted, never fatal (the writer thread blocks SIGPIPE for itself).
// Fixed memory from construction: post() allocates nothing and holds a mutex only to copy.
#pragma once

#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "panonav/status.hpp"

namespace panonav::app {

class LogQueue {
 public:
  // A statistics line (Pipeline::kLineBytes) with the prefix and newline fits; longer is cut.
  static constexpr std::size_t kLineBytes = 640;
  static constexpr std::size_t kLines = 64;

  LogQueue(int fd, const char* prefix);
  ~LogQueue();
  LogQueue(const LogQueue&) = delete;
  LogQueue& operator=(const LogQueue&) = delete;

  // Starts the writer thread (after the daemon's signals are blocked: it inherits the mask).
  Status start();
  // Queues "<prefix><line>\n"; never waits on the stream. Any thread.
  void post(const char* line);
  // Writes what is queued, waiting at most `patience`, and ends the writer thread. False when
  // the stream did not take it all in time: the rest is dropped, and a writer caught inside
  // write(2) on a stream that never drains is left to end with the process.
  bool close(std::chrono::milliseconds patience);

  std::uint64_t dropped() const;        // lines that found the queue full
  std::uint64_t failed_writes() const;  // lines the stream refused (EPIPE, EIO, ...)

 private:
  // Shared with the writer thread, which keeps it alive if it has to be left behind.
  struct State {
    State(int fd, const char* prefix);
    int fd;
    std::string prefix;
    std::mutex mutex;
    std::condition_variable changed;
    std::array<std::array<char, kLineBytes>, kLines> lines{};
    std::array<std::size_t, kLines> sizes{};
    // Lines dropped right after each queued line, reported after it: the log says where the gap is.
    std::array<std::uint64_t, kLines> dropped_after{};
    std::size_t head = 0;  // oldest queued line
    std::size_t count = 0;
    bool closing = false;
    bool finished = false;
    std::atomic<bool> abandon{false};  // stop waiting for the stream: close() ran out of time
    std::atomic<std::uint64_t> dropped{0};
    std::atomic<std::uint64_t> failed{0};
  };
  static void run(const std::shared_ptr<State>& state);
  static bool write_all(State& s, const char* data, std::size_t size);

  std::shared_ptr<State> state_;
  std::thread thread_;
};

}  // namespace panonav::app
