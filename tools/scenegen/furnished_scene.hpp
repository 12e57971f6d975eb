// SPDX-License-Identifier: Apache-2.0
// A furnished room of one of five kinds (living room, office, corridor, kitchen, bedroom) from
// the seed alone: the shell, Sweet Home 3D furniture, boards, columns and beams, lamps and
// windows, the robot's body, and the camera 0.2 to 1.6 m above the floor with a small tilt.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "assets/asset_library.hpp"
#include "room_plan.hpp"
#include "triangle_scene.hpp"

namespace panonav::scenegen {

struct FurnishedScene {
  TriangleScene scene;
  RoomPlan plan;
  std::vector<std::string> furniture;  // "label:name" of each placed piece
  double robot_radius = 0.0;           // of its base; 0 when no body is drawn
};

Result<FurnishedScene> furnished_scene(const AssetLibrary& lib, std::uint64_t seed);

}  // namespace panonav::scenegen
