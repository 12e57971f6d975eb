// SPDX-License-Identifier: Apache-2.0
// What `panonav eval` needs from a scene's JSON (docs/SCENEGEN.md): the image size, the camera's
// mount (height, pitch, roll), the options the exact sectors were computed with, and those
// sectors. Load-time only: parsing allocates.
#pragma once

#include <string>
#include <string_view>

#include "panonav/sectors.hpp"
#include "panonav/status.hpp"

namespace panonav::eval {

struct SceneMeta {
  int width = 0, height = 0;
  double camera_height_m = 0;  // above the floor
  double pitch_rad = 0, roll_rad = 0;
  // The options of the exact sectors (tools/scenegen/sector_truth.hpp).
  double min_obstacle_height_m = 0, robot_height_m = 0, max_range_m = 0;
  SectorScan truth;  // count = the scene's sector count; states free / obstacle (unknown allowed)
};

// Parses the text of a scene JSON; `name` (the path) prefixes every error, which names the key.
Result<SceneMeta> parse_scene_meta(std::string_view text, const std::string& name);

// Reads and parses the file at `path`.
Result<SceneMeta> read_scene_meta(const std::string& path);

}  // namespace panonav::eval
