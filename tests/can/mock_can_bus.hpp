// SPDX-License-Identifier: Apache-2.0
// A CanBus that records what is sent and hands back what a test queued for receiving.
#pragma once

#include <deque>
#include <vector>

#include "panonav/can_bus.hpp"

namespace panonav_test {

class MockCanBus : public panonav::CanBus {
 public:
  panonav::Status send(const panonav::CanFrame& frame) override {
    if (fail_sends) return panonav::io_error("mock bus: send refused");
    sent.push_back(frame);
    return panonav::Status::ok();
  }
  void end_of_scan() override { ++scans_ended; }
  panonav::Result<panonav::CanFrame> receive(std::chrono::milliseconds) override {
    if (incoming.empty()) return panonav::deadline_exceeded("mock bus: nothing to receive");
    panonav::CanFrame f = incoming.front();
    incoming.pop_front();
    return f;
  }

  std::vector<panonav::CanFrame> sent;
  std::deque<panonav::CanFrame> incoming;
  int scans_ended = 0;
  bool fail_sends = false;
};

}  // namespace panonav_test
