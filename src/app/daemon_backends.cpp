// SPDX-License-Identifier: Apache-2.0
#include "app/daemon_backends.hpp"

#include "panonav/can_buses.hpp"

namespace panonav::app {

std::string can_destination(const CanConfig& c) {
  const std::string fd = c.fd ? " (CAN FD)" : "";
  if (c.backend == CanBackend::kLog) {
    return "log " + c.log_path + " (as " + c.interface + (c.fd ? ", CAN FD" : "") + ")";
  }
  return c.interface + fd;
}

Result<std::unique_ptr<CanBus>> open_can_bus(const CanConfig& c) {
  CanBusOptions o;
  o.backend = c.backend;
  o.interface = c.interface;
  o.log_path = c.log_path;
  o.fd = c.fd;
  o.queue_frames = static_cast<std::size_t>(c.queue_frames);
  return panonav::open_can_bus(o);
}

}  // namespace panonav::app
