// SPDX-License-Identifier: Apache-2.0
// A self mask from a recording (docs/SECTORS.md, "The robot's own body"): while the robot
// moves, the world changes in every pixel and the robot's own body, fixed to the camera, does
// not. For `panonav mask`; allocates (it runs once, offline).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "panonav/status.hpp"
#include "vision/image.hpp"

namespace panonav::nav {

struct SelfMaskOptions {
  int threshold = 12;    // a pixel whose every channel stays within this range is static
  int open_radius = 1;   // opening (square, radius in pixels) removes static speckle
  int close_radius = 3;  // closing then fills holes in the body (specular highlights, say)
  // Keep only static regions touching the bottom row: the body is seen at the nadir, and a
  // featureless ceiling or a window's blown-out sky is static too.
  bool connected_to_nadir = true;
};

// width x height bytes, 255 = body, 0 = world. Frames must share one size; at least 2.
Result<std::vector<std::uint8_t>> self_mask_from_frames(std::span<const vision::ImageView> rgb,
                                                        const SelfMaskOptions& options = {});
Result<std::vector<std::uint8_t>> self_mask_from_frames(std::span<const vision::GrayView> grey,
                                                        const SelfMaskOptions& options = {});

}  // namespace panonav::nav
