// SPDX-License-Identifier: Apache-2.0
// A CanBus backed by a log file in can-utils' `candump -L` format, one frame a line:
//   (1700000000.123456) can0 301#7F0007040040E201      classic CAN
//   (1700000000.123456) can0 303##1<128 hex digits>     CAN FD, flags nibble after ##
// canplayer replays such a file onto a real bus and log2asc converts it. Writing records what
// the daemon sent; reading replays a capture into the consumer side.
// The writer appends (never through a symlink, only to a regular file) with one write(2) per
// frame: a frame send() reported is in the file even if the process dies right after, and the
// file holds whole lines only (a write cut short by a full disk is ended before the next line).
#pragma once

#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>

#include "panonav/can_bus.hpp"
#include "panonav/status.hpp"

namespace panonav {

// One line for `frame` at `time_us` microseconds since the epoch; `out` needs 200 bytes.
// Returns the length written, excluding the terminating NUL.
size_t format_candump_line(const CanFrame& frame, std::uint64_t time_us, const char* iface,
                           char* out, size_t capacity);
// Parses one line (trailing newline allowed); DataLoss naming the problem otherwise.
Result<CanFrame> parse_candump_line(const std::string& line);

class CanLogBus : public CanBus {
 public:
  using Clock = std::function<std::uint64_t()>;  // microseconds since the epoch

  // Appends to `path` (InvalidArgument naming it if it is a symlink or not a regular file); the
  // clock defaults to the system's real-time clock.
  static Result<CanLogBus> create_writer(const std::string& path, std::string iface,
                                         Clock clock = {});
  static Result<CanLogBus> open_reader(const std::string& path);

  CanLogBus(CanLogBus&& other) noexcept;
  CanLogBus& operator=(CanLogBus&& other) noexcept;
  CanLogBus(const CanLogBus&) = delete;
  CanLogBus& operator=(const CanLogBus&) = delete;
  ~CanLogBus() override;

  Status send(const CanFrame& frame) override;
  // The next frame of the file (the timeout does not apply), EndOfStream at its end.
  Result<CanFrame> receive(std::chrono::milliseconds timeout) override;
  CanBusCounters counters() const override { return counters_; }
  // Nothing to do: send() leaves nothing buffered. Kept for the backends' common interface.
  Status flush() override;

 private:
  CanLogBus(std::FILE* file, std::string path, std::string iface, Clock clock, bool writer);

  std::FILE* file_ = nullptr;
  std::string path_;
  std::string iface_;
  Clock clock_;
  bool writer_ = false;
  bool torn_ = false;  // the last write ended mid-line
  std::uint64_t line_ = 0;
  CanBusCounters counters_;
};

}  // namespace panonav
