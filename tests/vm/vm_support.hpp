// SPDX-License-Identifier: Apache-2.0
// What the in-VM tests share: shell commands, waiting for a condition, and can-utils' candump
// run in the background as the independent observer of what went onto a real CAN interface.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <functional>
#include <string>
#include <vector>

#include "panonav/can_bus.hpp"

namespace panonav::vm {

// Runs `command` with /bin/sh; the exit status (-1 when it did not exit) and what it printed
// on stdout and stderr together.
struct Ran {
  int code = -1;
  std::string out;
};
Ran sh(const std::string& command);

// Polls `done` every 10 ms until it is true or `limit` has passed; says which.
bool wait_until(const std::function<bool()>& done, std::chrono::milliseconds limit);

// CLOCK_MONOTONIC (steady_clock) now, in nanoseconds: the clock V4L2 stamps frames with.
std::int64_t monotonic_ns();

// Sets a V4L2 capture device's frame interval to 1/fps through a handle of its own (the setting
// belongs to the device, so it holds for whoever streams next). Empty on success, else why not.
// vivid's webcam input starts at a slow rate; 30 fps keeps the tests short.
std::string set_frame_rate(const std::string& device, int fps);

// One line of a `candump -L` log: the kernel's receive time and the frame.
struct LoggedFrame {
  double time_s = 0.0;
  CanFrame frame;
};

// `stdbuf -oL candump -L IFACE > file` in the background. start() returns once candump's socket is
// bound (its receiver shows in /proc/net/can/rcvlist_all), so no frame sent after it is missed.
class Candump {
 public:
  explicit Candump(std::string iface);
  ~Candump();
  Candump(const Candump&) = delete;
  Candump& operator=(const Candump&) = delete;

  // Empty on success, otherwise what went wrong.
  std::string start();
  // Waits until candump has logged every frame the kernel delivered to it, ends it with SIGINT
  // and parses the log. Lines
  // that do not parse go to *bad when it is given.
  std::vector<LoggedFrame> stop(std::vector<std::string>* bad = nullptr);
  const std::string& log_path() const { return log_; }

 private:
  std::string iface_;
  std::string log_;
  pid_t pid_ = -1;
};

// Receivers of raw CAN sockets the kernel has registered (lines of /proc/net/can/rcvlist_all
// that name `iface`).
int can_receivers(const std::string& iface);

}  // namespace panonav::vm
