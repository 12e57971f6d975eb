// SPDX-License-Identifier: Apache-2.0
// CanBus on a Linux SocketCAN raw socket. Writes never block the frame loop: frames go into a
// bounded queue that is flushed with non-blocking writes, and when the kernel's buffer is full
// (ENOBUFS) the oldest queued scan is dropped and counted. Error frames (bus-off, error
// passive, restarted) are received through CAN_RAW_ERR_FILTER and reported; when the interface
// goes down or away the socket is reopened on a later call.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "can/can_tx_queue.hpp"
#include "panonav/can_bus.hpp"
#include "panonav/status.hpp"

namespace panonav {

struct CanFilter {
  std::uint32_t id = 0;
  std::uint32_t mask = 0;  // kernel semantics: received when (frame.id & mask) == (id & mask)
};

struct SocketCanOptions {
  std::string interface;  // e.g. "can0"
  bool fd = false;        // enable CAN FD frames (the interface's MTU must allow them)
  size_t queue_frames = 1024;
  // Data frames the socket receives; empty receives none (a pure sender only sees errors).
  std::vector<CanFilter> receive_filters;
  std::chrono::milliseconds reopen_interval{200};
};

class SocketCanBus : public CanBus {
 public:
  static Result<std::unique_ptr<SocketCanBus>> open(SocketCanOptions options);
  ~SocketCanBus() override;
  SocketCanBus(const SocketCanBus&) = delete;
  SocketCanBus& operator=(const SocketCanBus&) = delete;

  Status send(const CanFrame& frame) override;
  void end_of_scan() override { queue_.end_of_scan(); }
  Result<CanFrame> receive(std::chrono::milliseconds timeout) override;
  CanBusCounters counters() const override;
  bool faulted() const override { return faulted_; }

  // Writes what the queue holds until the kernel refuses; reads pending error frames.
  Status flush() override;
  bool is_open() const { return fd_ >= 0; }
  size_t queued() const { return queue_.size(); }

 private:
  explicit SocketCanBus(SocketCanOptions options);
  Status open_socket();
  void close_socket();
  Status maybe_reopen();
  void on_error_frame(std::uint32_t id, const std::uint8_t* data);
  void drain_errors();

  SocketCanOptions options_;
  int fd_ = -1;
  CanTxQueue queue_;
  CanBusCounters counters_;
  // A scan that lost a frame (ENOBUFS, interface down): its remaining frames are dropped too,
  // since the receiver rejects an incomplete scan anyway.
  std::uint64_t cut_scan_ = UINT64_MAX;
  bool faulted_ = false;
  std::chrono::steady_clock::time_point last_open_try_{};
};

}  // namespace panonav
