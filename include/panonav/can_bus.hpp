// SPDX-License-Identifier: Apache-2.0
// A CAN bus as the daemon sees it: send a frame, receive one with a timeout. Backends live in
// the library (panonav/can_buses.hpp opens them: SocketCAN, candump log files); tests use a mock.
// The protocol on top is panonav_can.h (panonav::firmware_if), sent by panonav/can_scan_sender.hpp.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>

#include "panonav/status.hpp"

namespace panonav {

struct CanFrame {
  std::uint32_t id = 0;  // 11-bit standard ID
  std::uint8_t len = 0;  // 0..8, or a CAN FD length up to 64
  bool fd = false;       // sent as a CAN FD frame
  std::array<std::uint8_t, 64> data{};
};

// Failure modes are counted rather than logged (the per-frame path does not log).
struct CanBusCounters {
  std::uint64_t frames_sent = 0;
  std::uint64_t frames_dropped = 0;  // frames of scans dropped from the queue
  std::uint64_t scans_dropped = 0;   // whole scans dropped because the queue was full
  std::uint64_t error_frames = 0;
  std::uint64_t bus_off = 0;
  std::uint64_t error_passive = 0;
  std::uint64_t reopened = 0;  // the interface went away and was opened again
};

class CanBus {
 public:
  virtual ~CanBus() = default;
  // Never blocks: a backend that cannot send now queues or drops, and says so in its counters.
  virtual Status send(const CanFrame& frame) = 0;
  // Marks where one scan's frames end, so a backend that must drop can drop whole scans.
  virtual void end_of_scan() {}
  // DeadlineExceeded when no frame arrived within `timeout`; EndOfStream when a finite source
  // (a log file) has no more frames.
  virtual Result<CanFrame> receive(std::chrono::milliseconds timeout) = 0;
  virtual CanBusCounters counters() const { return {}; }
  // True while the bus or controller reports a fault (bus-off, error passive).
  virtual bool faulted() const { return false; }
  // Writes out what the backend still holds (SocketCAN's queue); after the STOP scan, say.
  virtual Status flush() { return Status::ok(); }
};

}  // namespace panonav
