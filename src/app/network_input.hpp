// SPDX-License-Identifier: Apache-2.0
// A decoded panorama of any size as the network's input, the same way for every command that
// takes image files (infer, calibrate): float RGB in [0, 1] at the model's size.
#pragma once

#include <string>
#include <vector>

#include "panonav/status.hpp"
#include "vision/image.hpp"
#include "vision/resize.hpp"

namespace panonav::app {

// "bicubic", "bilinear" or "area"; anything else is InvalidArgument naming --resize.
Result<vision::ResizeFilter> parse_resize_filter(const std::string& name);

// Fills `input` (resized to width * height * 3) from `image`. An image already at the model's
// size is converted exactly (value / 255), without resampling; any other size is resized with
// `filter` (bicubic is what the authors trained with).
Status image_to_network_input(const vision::RgbImage& image, int width, int height,
                              vision::ResizeFilter filter, std::vector<float>& input);

}  // namespace panonav::app
