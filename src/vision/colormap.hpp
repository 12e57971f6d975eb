// SPDX-License-Identifier: Apache-2.0
// Colours for showing network outputs: class labels in the FreDSNet authors' palette, depth in a
// perceptually ordered map. Both write into caller buffers and allocate nothing.
#pragma once

#include <cstdint>
#include <span>

#include "panonav/status.hpp"
#include "vision/image.hpp"

namespace panonav::vision {

struct Rgb8 {
  std::uint8_t r = 0, g = 0, b = 0;
  friend bool operator==(const Rgb8&, const Rgb8&) = default;
};

// The 14 FreDSNet classes in index order (docs/FREDSNET.md): <UNK>, beam, board, bookcase,
// ceiling, chair, clutter, column, door, floor, sofa, table, wall, window.
inline constexpr int kFredsnetClassCount = 14;
std::span<const Rgb8, kFredsnetClassCount> fredsnet_palette();

// The colour of `label`: the FreDSNet palette for 0..13; for 14..255, generated colours that
// differ from each other, from the palette and from black, so models with more classes still
// show every class distinctly.
Rgb8 label_color(std::uint8_t label);

// Writes label_color of each pixel. The views must have the same size.
Status colorize_labels(LabelView labels, MutableImageView out);

// The depth map's 256 colours, nearest (index 0, dark blue-violet) to farthest (255, light
// yellow); lightness rises monotonically.
inline constexpr int kDepthPaletteSize = 256;
std::span<const Rgb8, kDepthPaletteSize> depth_palette();

// The colour of `depth_m` on the fixed range [0, max_m]: entry round(depth_m / max_m * 255),
// with depths beyond max_m shown as the farthest colour. Invalid depths (zero, negative, NaN,
// infinite) are black, which no palette entry is. `max_m` must be positive and finite.
Rgb8 depth_color(float depth_m, float max_m);

// Writes depth_color of each pixel. The views must have the same size.
Status colorize_depth(DepthView depth, float max_m, MutableImageView out);

}  // namespace panonav::vision
