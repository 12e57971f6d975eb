// SPDX-License-Identifier: Apache-2.0
#include "app/scene_options.hpp"

namespace panonav::app {

nav::FreeSpaceOptions scene_free_space_options(nav::FreeSpaceOptions o, const eval::SceneMeta& m) {
  o.sectors = m.truth.count;
  o.mount_height_m = static_cast<float>(m.camera_height_m);
  o.pitch_rad = static_cast<float>(m.pitch_rad);
  o.roll_rad = static_cast<float>(m.roll_rad);
  o.min_obstacle_height_m = static_cast<float>(m.min_obstacle_height_m);
  o.robot_height_m = static_cast<float>(m.robot_height_m);
  o.max_range_m = static_cast<float>(m.max_range_m);
  return o;
}

}  // namespace panonav::app
