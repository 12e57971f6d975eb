// SPDX-License-Identifier: Apache-2.0
// When a replayed frame is due: in real time, frame i comes out (t_i - t_0) after the first one
// came out, with t the recorded timestamps; as fast as possible, at once. Looping is the
// camera's business; it hands in timestamps shifted by whole passes so that time runs on.
#pragma once

#include <chrono>
#include <cstdint>

namespace panonav::replay {

enum class ReplayPacing : std::uint8_t {
  kRealTime,  // sleep to the recorded timestamps
  kFastest,   // no waiting
};

struct ReplayOptions {
  ReplayPacing pacing = ReplayPacing::kRealTime;
  bool loop = false;  // start again after the last frame instead of ending the stream
  // Recordings only: play one whose frame count was never patched (the recorder died) up to
  // its last complete record, instead of refusing it.
  bool accept_unfinished = false;
};

class ReplayPacer {
 public:
  explicit ReplayPacer(ReplayPacing pacing) : pacing_(pacing) {}

  // The next frame waited for becomes the anchor (t_0) and comes out at once.
  void restart() { anchored_ = false; }

  // Sleeps until the frame recorded at `recorded_ns` is due, but not past `timeout`: true when
  // it is due, false when the timeout ran out first (the same frame is due later).
  bool wait(std::int64_t recorded_ns, std::chrono::milliseconds timeout);

 private:
  ReplayPacing pacing_;
  bool anchored_ = false;
  std::chrono::steady_clock::time_point anchor_wall_{};
  std::int64_t anchor_recorded_ns_ = 0;
};

}  // namespace panonav::replay
