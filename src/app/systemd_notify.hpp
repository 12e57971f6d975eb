// SPDX-License-Identifier: Apache-2.0
// systemd integration (Type=notify): readiness, the watchdog and stopping, through libsystemd's
// sd_notify. Without PANONAV_WITH_SYSTEMD, or when not started by systemd (no NOTIFY_SOCKET),
// every call does nothing.
#pragma once

#include <chrono>

namespace panonav::app {

// READY=1 with a status line.
void notify_ready(const char* status);
// STOPPING=1.
void notify_stopping();
// WATCHDOG=1.
void notify_watchdog();
// Half the WatchdogSec= the unit asks for (ping at least that often), or 0 when there is none.
std::chrono::microseconds watchdog_interval();
// True when this build talks to systemd.
bool systemd_available();

}  // namespace panonav::app
