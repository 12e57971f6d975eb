// SPDX-License-Identifier: Apache-2.0
// Free space around the robot as N azimuth sectors: the data the navigation stack and the
// motor controller consume. Angles follow ROS REP 103: x forward, y left, z up, angles
// counter-clockwise from x when seen from above; sector 0 is centred on the forward axis.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace panonav {

enum class SectorState : std::uint8_t {
  kUnknown = 0,   // too little valid evidence: never to be treated as free
  kFree = 1,      // no obstacle seen up to range_m (the farthest floor seen, or the cap)
  kObstacle = 2,  // the nearest obstacle is at range_m
};

inline constexpr int kMaxSectors = 360;

struct Sector {
  float range_m = 0.0f;  // horizontal distance from the robot's centre (or clearance)
  SectorState state = SectorState::kUnknown;
};

// One scan. Fixed capacity so it lives in static or stack storage and never allocates.
struct SectorScan {
  int count = 0;                            // number of sectors in use, 1..kMaxSectors
  float angle_increment_rad = 0.0f;         // 2 pi / count
  std::uint64_t timestamp_ns = 0;           // camera timestamp of the frame it came from
  std::uint32_t sequence = 0;               // frame sequence number
  std::array<Sector, kMaxSectors> sectors;  // sector i is centred on i * angle_increment_rad

  float centre_angle_rad(int i) const { return static_cast<float>(i) * angle_increment_rad; }
};

// "unknown", "free", "obstacle".
const char* sector_state_name(SectorState state);

// The scan as a planner's range array (the shape of ROS sensor_msgs/LaserScan): ranges[j] is at
// angle_min + j * angle_increment, with angle_min = -(count / 2) * angle_increment so the array
// runs from behind the robot, through its right, forward, left, back to behind (counter-clockwise).
// Conventions follow ROS REP 117: an obstacle gives its range; a free sector whose free distance
// reached range_max gives +inf ("nothing within range"); a free sector that saw floor only up to
// a shorter distance gives that distance, because what lies beyond it was not seen and must not
// be reported as open; an unknown sector gives NaN.
struct LaserScan {
  int count = 0;
  float angle_min = 0.0f;
  float angle_increment = 0.0f;
  float range_max = 0.0f;
  std::array<float, kMaxSectors> ranges{};
};

LaserScan to_laser_scan(const SectorScan& scan, float range_max);

}  // namespace panonav
