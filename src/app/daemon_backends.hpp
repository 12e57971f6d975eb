// SPDX-License-Identifier: Apache-2.0
// The camera and CAN backends a daemon configuration names, opened (not started) through the
// library's factories (panonav/cameras.hpp, panonav/can_buses.hpp).
#pragma once

#include <memory>
#include <string>

#include "app/daemon_config.hpp"
#include "panonav/camera.hpp"
#include "panonav/can_bus.hpp"

namespace panonav::app {

Result<std::unique_ptr<CanBus>> open_can_bus(const CanConfig& config);

// Where the frames go, for the start-up line: "can0", "can0 (CAN FD)", or for the log backend
// "log /var/log/can.log (as can0)" (the interface is only the name written in the log).
std::string can_destination(const CanConfig& config);

}  // namespace panonav::app
