// SPDX-License-Identifier: Apache-2.0
// Where the live view (app/web_view.hpp) takes the pipeline's results from, without ever
// slowing it: the inference thread offers each result and returns at once; a copy is made only
// while the view wants one (scan and diagnostics always, the pixels only while a client watches
// the overlay), into buffers sized at create(), handed over newest-wins (app/newest_slot.hpp).
// The view reads the newest result on its own thread.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

#include "app/newest_slot.hpp"
#include "nav/free_space_diagnostics.hpp"
#include "panonav/engine.hpp"
#include "panonav/sectors.hpp"
#include "panonav/status.hpp"

namespace panonav::app {

struct ViewFrame {
  int width = 0, height = 0;
  bool has_pixels = false;   // input, depth and labels hold this frame
  std::vector<float> input;  // H x W x 3, the network input in [0, 1]
  std::vector<float> depth;  // H x W, metres
  std::vector<std::uint8_t> labels;
  SectorScan scan;
  bool has_diagnostics = false;
  nav::FreeSpaceDiagnostics diagnostics;
  std::uint64_t sequence = 0;  // results offered before this one
  std::int64_t camera_ns = 0;  // the frame's camera timestamp
  double inference_ms = 0;     // from the frame's capture to the end of its sectors
};

class ViewTap {
 public:
  // Buffers for results of a width x height network.
  static Result<std::unique_ptr<ViewTap>> create(int width, int height);

  // Inference thread: a good result. `outputs` / `diagnostics` may be null. Allocates nothing;
  // copies only what the reader wants.
  void offer(const float* input, const InferenceOutputs* outputs, const SectorScan& scan,
             const nav::FreeSpaceDiagnostics* diagnostics, std::int64_t camera_ns,
             double inference_ms);

  // Reader: whether the next offers should copy the pixels too.
  void want_pixels(bool on) { want_pixels_.store(on, std::memory_order_relaxed); }
  // Reader: true when a result newer than the last one taken is in frame().
  bool take() { return slot_.take(); }
  const ViewFrame& frame() const { return frames_[static_cast<std::size_t>(slot_.read_index())]; }
  std::uint64_t offered() const { return offered_.load(std::memory_order_relaxed); }
  // Reader: sleeps until an offer (or wake()) after `seen` = wake_count(), read before take().
  std::uint32_t wake_count() const { return slot_.wake_count(); }
  void wait(std::uint32_t seen) const { slot_.wait(seen); }
  void wake() { slot_.wake(); }

 private:
  ViewTap() = default;
  NewestSlot slot_;
  std::array<ViewFrame, NewestSlot::kBuffers> frames_;
  std::atomic<bool> want_pixels_{false};
  std::atomic<std::uint64_t> offered_{0};
};

}  // namespace panonav::app
