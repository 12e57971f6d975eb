// SPDX-License-Identifier: Apache-2.0
#include <limits>

#include "panonav/sectors.hpp"

namespace panonav {

const char* sector_state_name(SectorState state) {
  switch (state) {
    case SectorState::kFree:
      return "free";
    case SectorState::kObstacle:
      return "obstacle";
    case SectorState::kUnknown:
      break;
  }
  return "unknown";
}

LaserScan to_laser_scan(const SectorScan& scan, float range_max) {
  LaserScan ls;
  const int n = scan.count < 0 ? 0 : (scan.count > kMaxSectors ? kMaxSectors : scan.count);
  ls.count = n;
  ls.angle_increment = scan.angle_increment_rad;
  ls.angle_min = -static_cast<float>(n / 2) * scan.angle_increment_rad;
  ls.range_max = range_max;
  for (int j = 0; j < n; ++j) {
    const Sector& s = scan.sectors[static_cast<std::size_t>((j + n - n / 2) % n)];
    float r = std::numeric_limits<float>::quiet_NaN();
    if (s.state == SectorState::kObstacle) {
      r = s.range_m;
    } else if (s.state == SectorState::kFree) {
      r = s.range_m >= range_max ? std::numeric_limits<float>::infinity() : s.range_m;
    }
    ls.ranges[static_cast<std::size_t>(j)] = r;
  }
  return ls;
}

}  // namespace panonav
