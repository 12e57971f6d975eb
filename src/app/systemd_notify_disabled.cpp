// SPDX-License-Identifier: Apache-2.0
// The build without libsystemd: nothing to tell.
#include "app/systemd_notify.hpp"

namespace panonav::app {

void notify_ready(const char*) {}
void notify_stopping() {}
void notify_watchdog() {}
std::chrono::microseconds watchdog_interval() {
  return std::chrono::microseconds(0);
}
bool systemd_available() {
  return false;
}

}  // namespace panonav::app
