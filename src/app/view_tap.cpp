// SPDX-License-Identifier: Apache-2.0
#include "app/view_tap.hpp"

#include <algorithm>
#include <new>

namespace panonav::app {

Result<std::unique_ptr<ViewTap>> ViewTap::create(int width, int height) {
  if (width <= 0 || height <= 0) return invalid_argument("view tap: empty network output");
  std::unique_ptr<ViewTap> tap(new (std::nothrow) ViewTap());
  if (!tap) return resource_exhausted("view tap: no memory");
  const auto n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  for (ViewFrame& f : tap->frames_) {
    f.width = width;
    f.height = height;
    f.input.resize(n * 3);
    f.depth.resize(n);
    f.labels.resize(n);
  }
  return tap;
}

void ViewTap::offer(const float* input, const InferenceOutputs* outputs, const SectorScan& scan,
                    const nav::FreeSpaceDiagnostics* diagnostics, std::int64_t camera_ns,
                    double inference_ms) {
  ViewFrame& f = frames_[static_cast<std::size_t>(slot_.write_index())];
  const auto n = f.depth.size();
  f.has_pixels = want_pixels_.load(std::memory_order_relaxed) && outputs != nullptr &&
                 outputs->width == f.width && outputs->height == f.height;
  if (f.has_pixels) {
    std::copy(input, input + n * 3, f.input.begin());
    std::copy(outputs->depth, outputs->depth + n, f.depth.begin());
    std::copy(outputs->labels, outputs->labels + n, f.labels.begin());
  }
  f.scan = scan;
  f.has_diagnostics = diagnostics != nullptr;
  if (diagnostics != nullptr) f.diagnostics = *diagnostics;
  f.sequence = offered_.fetch_add(1, std::memory_order_relaxed);
  f.camera_ns = camera_ns;
  f.inference_ms = inference_ms;
  slot_.publish();
}

}  // namespace panonav::app
