// SPDX-License-Identifier: Apache-2.0
// A camera decorator that takes time like a real one: a timeout step waits the whole timeout
// and a frame step waits one frame interval, so faults last long enough for heartbeats to see
// them. Allocation-free per frame like the camera it wraps.
#pragma once

#include <chrono>
#include <thread>

#include "camera/mock_camera.hpp"

namespace panonav_test {

class PacedCamera : public panonav::Camera {
 public:
  PacedCamera(panonav::Camera& inner, std::chrono::microseconds frame_interval)
      : inner_(inner), interval_(frame_interval) {}

  panonav::Status start() override { return inner_.start(); }
  panonav::Status next(panonav::Frame* frame, std::chrono::milliseconds timeout) override {
    panonav::Status s = inner_.next(frame, timeout);
    if (panonav::is_camera_timeout(s)) {
      std::this_thread::sleep_for(timeout);
    } else if (s.is_ok()) {
      std::this_thread::sleep_for(interval_);
    }
    return s;
  }
  panonav::Status release(panonav::Frame* frame) override { return inner_.release(frame); }
  void stop() override { inner_.stop(); }
  panonav::CameraFormat format() const override { return inner_.format(); }
  panonav::CameraStats stats() const override { return inner_.stats(); }
  int max_held() const override { return inner_.max_held(); }

 private:
  panonav::Camera& inner_;
  std::chrono::microseconds interval_;
};

}  // namespace panonav_test
