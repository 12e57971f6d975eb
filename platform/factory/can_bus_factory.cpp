// SPDX-License-Identifier: Apache-2.0
// The one place that picks a CAN backend (panonav/can_buses.hpp).
#include "can/can_log_bus.hpp"
#include "panonav/can_buses.hpp"
#if defined(__linux__)
#include "can/socketcan_bus.hpp"
#endif

namespace panonav {

Result<std::unique_ptr<CanBus>> open_can_bus(const CanBusOptions& c) {
  if (c.backend == CanBusBackend::kLog) {
    PANONAV_ASSIGN_OR_RETURN(CanLogBus log, CanLogBus::create_writer(c.log_path, c.interface));
    return std::unique_ptr<CanBus>(std::make_unique<CanLogBus>(std::move(log)));
  }
#if defined(__linux__)
  SocketCanOptions o;
  o.interface = c.interface;
  o.fd = c.fd;
  o.queue_frames = c.queue_frames;
  PANONAV_ASSIGN_OR_RETURN(std::unique_ptr<SocketCanBus> bus, SocketCanBus::open(o));
  return std::unique_ptr<CanBus>(std::move(bus));
#else
  return unsupported("CAN backend SocketCAN needs Linux; the log backend works everywhere");
#endif
}

Result<std::unique_ptr<CanBus>> open_can_log_reader(const std::string& path) {
  PANONAV_ASSIGN_OR_RETURN(CanLogBus log, CanLogBus::open_reader(path));
  return std::unique_ptr<CanBus>(std::make_unique<CanLogBus>(std::move(log)));
}

}  // namespace panonav
