// SPDX-License-Identifier: Apache-2.0
#include "app/systemd_notify.hpp"

#include <systemd/sd-daemon.h>

#include <cstdint>
#include <string>

namespace panonav::app {

void notify_ready(const char* status) {
  const std::string msg = std::string("READY=1\nSTATUS=") + status;
  sd_notify(0, msg.c_str());
}

void notify_stopping() {
  sd_notify(0, "STOPPING=1");
}

void notify_watchdog() {
  sd_notify(0, "WATCHDOG=1");
}

std::chrono::microseconds watchdog_interval() {
  std::uint64_t usec = 0;
  if (sd_watchdog_enabled(0, &usec) <= 0) return std::chrono::microseconds(0);
  return std::chrono::microseconds(usec / 2);
}

bool systemd_available() {
  return true;
}

}  // namespace panonav::app
