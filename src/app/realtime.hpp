// SPDX-License-Identifier: Apache-2.0
// The process-wide real-time settings of the daemon, applied once before any thread starts so
// that every thread (the engine's workers too) inherits them: CPU affinity, SCHED_FIFO priority
// and locked memory. Each failure says what was not permitted and how to permit it.
#pragma once

#include "app/daemon_config.hpp"
#include "panonav/status.hpp"

namespace panonav::app {

Status apply_realtime(const RealtimeConfig& config);

}  // namespace panonav::app
