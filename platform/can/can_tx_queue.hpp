// SPDX-License-Identifier: Apache-2.0
// The bounded transmit queue of the SocketCAN backend. Frames are tagged with the scan they
// belong to; when space runs out the oldest whole scan goes, because half a scan is useless to
// the receiver and a newer scan supersedes an older one. Sized once; never allocates after.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "panonav/can_bus.hpp"

namespace panonav {

class CanTxQueue {
 public:
  explicit CanTxQueue(size_t capacity) : ring_(capacity == 0 ? 1 : capacity) {}

  // Queues a frame of the current scan, dropping oldest scans until it fits. A single scan
  // larger than the queue loses its own oldest frames.
  void push(const CanFrame& frame);
  // Frames pushed after this belong to the next scan.
  void end_of_scan() { ++scan_; }
  bool empty() const { return size_ == 0; }
  size_t size() const { return size_; }
  const CanFrame& front() const { return ring_[head_].frame; }
  // The scans of the oldest and the newest queued frame (valid when not empty), and the scan
  // frames pushed now belong to.
  std::uint64_t front_scan() const { return ring_[head_].scan; }
  std::uint64_t back_scan() const { return ring_[(head_ + size_ - 1) % ring_.size()].scan; }
  std::uint64_t current_scan() const { return scan_; }
  void pop();
  // Drops every queued frame of the oldest scan; returns how many frames went.
  size_t drop_oldest_scan();

  std::uint64_t scans_dropped() const { return scans_dropped_; }
  std::uint64_t frames_dropped() const { return frames_dropped_; }

 private:
  struct Entry {
    CanFrame frame;
    std::uint64_t scan = 0;
  };
  std::vector<Entry> ring_;
  size_t head_ = 0;
  size_t size_ = 0;
  std::uint64_t scan_ = 0;
  std::uint64_t scans_dropped_ = 0;
  std::uint64_t frames_dropped_ = 0;
};

}  // namespace panonav
