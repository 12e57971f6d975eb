// SPDX-License-Identifier: Apache-2.0
#include "app/scan_summary.hpp"

#include <cstddef>
#include <numbers>

namespace panonav::app {

double bearing_deg(const SectorScan& scan, int i) {
  double d = static_cast<double>(scan.angle_increment_rad) * i * 180.0 / std::numbers::pi;
  // The float increment times N/2 lands a hair either side of 180: behind is +180 either way.
  if (d > 180.0 + 1e-4) d -= 360.0;
  return d;
}

std::optional<NearestObstacle> nearest_obstacle(const SectorScan& scan) {
  int nearest = -1;
  for (int i = 0; i < scan.count; ++i) {
    const Sector& s = scan.sectors[static_cast<std::size_t>(i)];
    if (s.state == SectorState::kObstacle &&
        (nearest < 0 || s.range_m < scan.sectors[static_cast<std::size_t>(nearest)].range_m)) {
      nearest = i;
    }
  }
  if (nearest < 0) return std::nullopt;
  return NearestObstacle{nearest, scan.sectors[static_cast<std::size_t>(nearest)].range_m,
                         bearing_deg(scan, nearest)};
}

SectorCounts count_sectors(const SectorScan& scan) {
  SectorCounts c;
  for (int i = 0; i < scan.count; ++i) {
    switch (scan.sectors[static_cast<std::size_t>(i)].state) {
      case SectorState::kFree:
        ++c.free;
        break;
      case SectorState::kObstacle:
        ++c.obstacle;
        break;
      case SectorState::kUnknown:
        ++c.unknown;
        break;
    }
  }
  return c;
}

}  // namespace panonav::app
