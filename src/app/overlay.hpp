// SPDX-License-Identifier: Apache-2.0
// The diagnostic picture of one frame that `panonav replay` writes: the network input blended
// with its semantic colours (top left), the depth colour map (bottom left) and the sector scan
// seen from above (right), all at the model's resolution:
//
//   +---------------+---------+
//   | RGB+semantics |  polar  |   W + 2H wide, 2H high
//   +---------------+  plot   |
//   |     depth     | 2H x 2H |
//   +---------------+---------+
#pragma once

#include "panonav/engine.hpp"
#include "panonav/sectors.hpp"
#include "panonav/status.hpp"
#include "vision/image.hpp"

namespace panonav::app {

// The overlay's size for network outputs of width x height.
inline int overlay_width(int width, int height) {
  return width + 2 * height;
}
inline int overlay_height(int height) {
  return 2 * height;
}

// `input`: the network input (H x W x 3 floats in [0, 1], tightly packed); `out` its outputs;
// depth and the plot are scaled to `max_range_m`. `canvas` must be overlay_width x
// overlay_height.
Status draw_overlay(const float* input, const InferenceOutputs& out, const SectorScan& scan,
                    float max_range_m, vision::MutableImageView canvas);

}  // namespace panonav::app
