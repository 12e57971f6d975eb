// SPDX-License-Identifier: Apache-2.0
// What a person asks of a scan first: where the nearest obstacle is and how much is free. One
// definition for the replay's printed line, its overlay and its index page, so that the three
// never name different sectors.
#pragma once

#include <optional>

#include "panonav/sectors.hpp"

namespace panonav::app {

// Sector i's centre in degrees counter-clockwise from forward, in (-180, 180]: the way a person
// says "left" (positive) or "right" (negative) rather than 0..360.
double bearing_deg(const SectorScan& scan, int i);

struct NearestObstacle {
  int sector = 0;
  float range_m = 0.0f;  // as the scan reports it (clearance when a footprint is configured)
  double bearing_deg = 0.0;
};

// The obstacle sector with the smallest range; of equal ranges the lowest index. None when no
// sector is an obstacle.
std::optional<NearestObstacle> nearest_obstacle(const SectorScan& scan);

struct SectorCounts {
  int free = 0, obstacle = 0, unknown = 0;
};
SectorCounts count_sectors(const SectorScan& scan);

}  // namespace panonav::app
