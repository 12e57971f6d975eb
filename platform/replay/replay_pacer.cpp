// SPDX-License-Identifier: Apache-2.0
#include "replay/replay_pacer.hpp"

#include <thread>

namespace panonav::replay {

bool ReplayPacer::wait(std::int64_t recorded_ns, std::chrono::milliseconds timeout) {
  if (pacing_ == ReplayPacing::kFastest) return true;
  const auto now = std::chrono::steady_clock::now();
  if (!anchored_) {
    anchored_ = true;
    anchor_wall_ = now;
    anchor_recorded_ns_ = recorded_ns;
    return true;
  }
  const auto due = anchor_wall_ + std::chrono::nanoseconds(recorded_ns - anchor_recorded_ns_);
  if (due <= now) return true;
  const auto limit = now + timeout;
  if (due > limit) {
    std::this_thread::sleep_until(limit);
    return false;
  }
  std::this_thread::sleep_until(due);
  return true;
}

}  // namespace panonav::replay
