// SPDX-License-Identifier: Apache-2.0
// The camera and CAN backends a configuration names, opened (not started): the one place where
// the daemon picks platform code.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "app/daemon_config.hpp"
#include "panonav/camera.hpp"
#include "panonav/can_bus.hpp"

namespace panonav::app {

Result<std::unique_ptr<Camera>> open_camera(const CameraConfig& config);

struct OpenedBus {
  std::unique_ptr<CanBus> bus;
  std::function<Status()> flush;  // writes out what the backend still holds
};
Result<OpenedBus> open_can_bus(const CanConfig& config);

// Where the frames go, for the start-up line: "can0", "can0 (CAN FD)", or for the log backend
// "log /var/log/can.log (as can0)" (the interface is only the name written in the log).
std::string can_destination(const CanConfig& config);

// True for backends whose Frame::timestamp_ns is CLOCK_MONOTONIC capture time.
bool camera_clock_is_monotonic(CameraBackend backend);

}  // namespace panonav::app
