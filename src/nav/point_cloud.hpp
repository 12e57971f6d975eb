// SPDX-License-Identifier: Apache-2.0
// A depth map as points in the robot frame (docs/SECTORS.md, "Frames and angles"): each pixel's
// equirectangular ray, turned by the mount's rotation, from the camera's position, out to the
// depth times the scale FreeSpace fitted ("Depth scale"). For `panonav infer --cloud` and
// `panonav replay --cloud`: a user sees in a point-cloud viewer what the sectors were made of.
// Load-time code: it allocates.
#pragma once

#include <cstdint>
#include <vector>

#include "nav/free_space_options.hpp"
#include "panonav/status.hpp"
#include "vision/image.hpp"

namespace panonav::nav {

struct CloudPoint {
  float x = 0, y = 0, z = 0;  // metres, robot frame (REP 103: x forward, y left, z up)
  std::uint32_t pixel = 0;    // row-major index into the depth map, for its colour and label
};

// Replaces *out with one point per pixel whose depth is finite and > 0 (what FreeSpace counts
// as evidence) and, with max_range_m > 0, whose scaled depth is at most max_range_m. `scale`
// must be finite and > 0. Only the mount fields of `mount` are used.
Status depth_to_points(const FreeSpaceOptions& mount, vision::DepthView depth, float scale,
                       float max_range_m, std::vector<CloudPoint>* out);

}  // namespace panonav::nav
