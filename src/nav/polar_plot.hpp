// SPDX-License-Identifier: Apache-2.0
// A scan drawn from above for diagnostics: the robot at the image's centre facing up (its left
// is the image's left), each sector a wedge filled out to its range (free green, obstacle red
// with a bright rim at the obstacle, unknown grey over the whole radius), rings every metre.
#pragma once

#include <cstdint>

#include "panonav/sectors.hpp"
#include "panonav/status.hpp"
#include "vision/image.hpp"

namespace panonav::nav {

struct PlotColours {
  static constexpr std::uint8_t kBackground[3] = {16, 16, 16};
  static constexpr std::uint8_t kFree[3] = {40, 170, 60};
  static constexpr std::uint8_t kObstacle[3] = {150, 30, 30};
  static constexpr std::uint8_t kObstacleRim[3] = {255, 60, 60};
  static constexpr std::uint8_t kUnknown[3] = {90, 90, 90};
  static constexpr std::uint8_t kRing[3] = {200, 200, 200};
};

// Draws `scan` into `out` (square, at least 16 pixels a side); the image's half width is
// `max_range_m`. Writes every pixel; allocates nothing.
Status draw_polar_plot(const SectorScan& scan, float max_range_m, vision::MutableImageView out);

}  // namespace panonav::nav
