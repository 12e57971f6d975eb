// SPDX-License-Identifier: Apache-2.0
// Test doubles around the pipeline: a CAN bus that records every frame (fixed capacity, safe to
// read from the test thread while the pipeline's CAN thread writes) with switches for write
// failures and bus-off, and the decoder of what it recorded through firmware_if's own receiver.
#pragma once

#include <atomic>
#include <cstdint>
#include <vector>

#include "panonav/can_bus.hpp"
#include "panonav/can_scan_sender.hpp"
#include "scan_assembler.h"

namespace panonav_test {

class RecordingCanBus : public panonav::CanBus {
 public:
  explicit RecordingCanBus(std::size_t capacity) : frames_(capacity) {}

  // Only the pipeline's CAN thread calls send(); count() publishes each frame to readers.
  panonav::Status send(const panonav::CanFrame& frame) override {
    if (fail_sends.load()) return panonav::io_error("test bus: refused");
    const std::size_t i = count_.load(std::memory_order_relaxed);
    if (i == frames_.size()) return panonav::resource_exhausted("test bus: full");
    frames_[i] = frame;
    count_.store(i + 1, std::memory_order_release);
    return panonav::Status::ok();
  }
  panonav::Result<panonav::CanFrame> receive(std::chrono::milliseconds) override {
    return panonav::deadline_exceeded("test bus: nothing");
  }
  bool faulted() const override { return bus_off.load(); }

  std::size_t count() const { return count_.load(std::memory_order_acquire); }
  std::vector<panonav::CanFrame> frames() const {
    return {frames_.begin(), frames_.begin() + static_cast<long>(count())};
  }

  std::atomic<bool> fail_sends{false};
  std::atomic<bool> bus_off{false};

 private:
  std::vector<panonav::CanFrame> frames_;
  std::atomic<std::size_t> count_{0};
};

// A bus that only counts what it is sent: for runs too long to keep every frame.
class CountingCanBus : public panonav::CanBus {
 public:
  panonav::Status send(const panonav::CanFrame& frame) override {
    last_id.store(frame.id, std::memory_order_relaxed);
    sent.fetch_add(1, std::memory_order_relaxed);
    return panonav::Status::ok();
  }
  panonav::Result<panonav::CanFrame> receive(std::chrono::milliseconds) override {
    return panonav::deadline_exceeded("test bus: nothing");
  }
  std::atomic<std::uint64_t> sent{0};
  std::atomic<std::uint32_t> last_id{0};
};

// What a receiver made of the frames, in order.
struct Event {
  bool is_scan = false;
  panonav_can_scan scan{};
  panonav_can_status status{};
};

struct Decoded {
  std::vector<Event> events;
  std::vector<panonav_can_scan> scans;
  std::vector<panonav_can_status> statuses;
  int rejected = 0;  // frames the receiver refused (CRC, order, stale, ...)
  int ignored = 0;
};

inline Decoded decode(const std::vector<panonav::CanFrame>& frames,
                      std::uint32_t base_id = PANONAV_CAN_DEFAULT_BASE_ID) {
  Decoded d;
  panonav_can_rx rx;
  panonav_can_rx_init(&rx, base_id, 1000);
  for (const panonav::CanFrame& f : frames) {
    const panonav_can_frame cf = panonav::from_can_frame(f);
    panonav_can_status st{};
    const int rc = panonav_can_rx_feed(&rx, &cf, 0, &st);
    if (rc == PANONAV_CAN_RX_SCAN) {
      Event e;
      e.is_scan = true;
      e.scan = rx.scan;
      d.events.push_back(e);
      d.scans.push_back(rx.scan);
    } else if (rc == PANONAV_CAN_RX_STATUS) {
      Event e;
      e.status = st;
      d.events.push_back(e);
      d.statuses.push_back(st);
    } else if (rc == PANONAV_CAN_RX_IGNORED) {
      ++d.ignored;
    } else if (rc < 0) {
      ++d.rejected;
    }
  }
  return d;
}

inline bool all_unknown(const panonav_can_scan& s) {
  for (int i = 0; i < s.header.count; ++i) {
    if (s.sectors[i].state != PANONAV_CAN_STATE_UNKNOWN || s.sectors[i].range_cm != 0) {
      return false;
    }
  }
  return true;
}

inline bool is_stop(const panonav_can_scan& s) {
  return (s.header.flags & PANONAV_CAN_SCAN_FLAG_STOP) != 0;
}

}  // namespace panonav_test
