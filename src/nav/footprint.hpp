// SPDX-License-Identifier: Apache-2.0
// How far the robot's own outline reaches in each direction, so that sector ranges can become
// clearances.
#pragma once

#include "nav/free_space_options.hpp"
#include "panonav/status.hpp"

namespace panonav::nav {

// 3..kMaxVertices finite vertices, with the robot's centre strictly inside.
Status validate_footprint(const Footprint& footprint);

// The farthest the outline reaches from the centre at any azimuth in [lo_rad, hi_rad]
// (sampled densely, plus the vertices that fall inside the interval).
float footprint_extent(const Footprint& footprint, double lo_rad, double hi_rad);

}  // namespace panonav::nav
