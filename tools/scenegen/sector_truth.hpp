// SPDX-License-Identifier: Apache-2.0
// Exact free-space sectors from the scene's geometry (the definition of docs/SECTORS.md applied
// to every surface point, not to pixels): robot frame origin on the floor under the camera,
// forward along the camera's yaw; sector i covers azimuths [i - 1/2, i + 1/2) * 2 pi / N; its
// range is the smallest horizontal distance from the robot's vertical axis to any obstacle point
// in it, an obstacle point being a solid surface point with height in
// [min_obstacle_height, robot_height]. Sectors with none nearer than max_range are free at
// max_range.
#pragma once

#include <vector>

#include "scene.hpp"

namespace panonav::scenegen {

struct SectorTruthOptions {
  int sectors = 72;
  double min_obstacle_height_m = 0.05;
  double robot_height_m = 1.0;
  double max_range_m = 10.0;
};

struct SectorTruth {
  bool obstacle = false;  // false: free up to max_range
  double range_m = 0.0;
};

// `options.sectors` must be at least 1.
std::vector<SectorTruth> exact_sectors(const Scene& scene, const SectorTruthOptions& options);

}  // namespace panonav::scenegen
