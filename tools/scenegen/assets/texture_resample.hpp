// SPDX-License-Identifier: Apache-2.0
// Textures as the renderer gets them: 8-bit sRGB, no side longer than a bound. A furniture
// model's textures are seen from a metre or more at panorama resolution (a 512 x 256 pixel
// panorama spends 0.7 degrees on a pixel, about 1 cm at 1 m), so 256 pixels over a model's
// part lose nothing visible and keep a furnished room's textures to a few megabytes.
#pragma once

#include "srgb.hpp"  // srgb_to_linear, linear_to_srgb

#include <cstdint>
#include <span>
#include <string>

#include "triangle_scene.hpp"

namespace panonav::scenegen {

// `rgb` is width x height x 3 (rows top to bottom). The image is reduced, keeping its aspect
// ratio, until neither side exceeds max_side, with a box filter: each output pixel is the
// area-weighted mean of the source pixels it covers, taken in linear light (a mean of sRGB codes
// would darken fine light-dark detail). Smaller images are copied unchanged. width, height and
// max_side must be positive.
TextureImage downscale_texture(std::string name, int width, int height,
                               std::span<const std::uint8_t> rgb, int max_side);

}  // namespace panonav::scenegen
