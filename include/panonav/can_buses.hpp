// SPDX-License-Identifier: Apache-2.0
// Opening a CAN bus from a configuration struct: SocketCAN (Linux) or a can-utils `candump -L`
// log file, behind the CanBus interface of panonav/can_bus.hpp (docs/PROTOCOL.md).
#pragma once

#include <cstddef>
#include <memory>
#include <string>

#include "panonav/can_bus.hpp"
#include "panonav/status.hpp"

namespace panonav {

enum class CanBusBackend : std::uint8_t {
  kSocketCan,  // a SocketCAN raw socket on `interface`
  kLog,        // frames appended to `log_path` as `candump -L` lines, under the name `interface`
};

struct CanBusOptions {
  CanBusBackend backend = CanBusBackend::kSocketCan;
  std::string interface = "can0";
  std::string log_path;  // kLog only
  bool fd = false;       // CAN FD frames (the interface's MTU must allow them)
  // SocketCAN's transmit queue, in frames: when the kernel's buffer is full whole scans are
  // dropped from it, oldest first, and counted (CanBusCounters).
  std::size_t queue_frames = 1024;
};

// A bus that sends (and, for SocketCAN, reports bus errors). Errors name the interface or file:
// NotFound (no such interface), InvalidArgument (a log path that is a symlink or not a regular
// file, a bad interface name), IoError.
Result<std::unique_ptr<CanBus>> open_can_bus(const CanBusOptions& options);

// A log file's frames in order through receive() (EndOfStream at its end): for testing a
// consumer on what the daemon sent.
Result<std::unique_ptr<CanBus>> open_can_log_reader(const std::string& path);

}  // namespace panonav
