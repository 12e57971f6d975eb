// SPDX-License-Identifier: Apache-2.0
#include "can/can_tx_queue.hpp"

namespace panonav {

void CanTxQueue::push(const CanFrame& frame) {
  while (size_ == ring_.size()) {
    if (ring_[head_].scan == scan_) {
      // The scan being queued is itself too large: its oldest frame goes.
      pop();
      ++frames_dropped_;
    } else {
      drop_oldest_scan();
    }
  }
  Entry& e = ring_[(head_ + size_) % ring_.size()];
  e.frame = frame;
  e.scan = scan_;
  ++size_;
}

void CanTxQueue::pop() {
  if (size_ == 0) return;
  head_ = (head_ + 1) % ring_.size();
  --size_;
}

size_t CanTxQueue::drop_oldest_scan() {
  if (size_ == 0) return 0;
  const std::uint64_t victim = ring_[head_].scan;
  size_t n = 0;
  while (size_ > 0 && ring_[head_].scan == victim) {
    pop();
    ++n;
  }
  frames_dropped_ += n;
  ++scans_dropped_;
  return n;
}

}  // namespace panonav
