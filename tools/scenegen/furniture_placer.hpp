// SPDX-License-Identifier: Apache-2.0
// Furnishes a room from the asset library the way people furnish them: large pieces with their
// backs to the walls facing into the room, tables with chairs around them, clutter on floors
// and table tops, people standing about; nothing overlaps, doorways and the robot's own spot
// stay clear.
#pragma once

#include <string>
#include <vector>

#include "assets/asset_library.hpp"
#include "rng.hpp"
#include "room_plan.hpp"
#include "scene_assembler.hpp"

namespace panonav::scenegen {

// An oriented footprint on the floor (centre, size along its own x and y, yaw).
struct Footprint {
  double cx = 0.0, cy = 0.0, w = 0.0, d = 0.0, yaw = 0.0, top = 0.0;
};

struct FurnishResult {
  std::vector<std::string> placed;  // "label:name" of each piece, for the scene's JSON
  std::vector<Footprint> footprints;
};

// `keep_clear` discs (x, y, radius) stay empty (the robot and its camera).
Result<FurnishResult> furnish_room(Rng& rng, const RoomPlan& plan, const AssetLibrary& lib,
                                   const std::vector<std::array<double, 3>>& keep_clear,
                                   SceneAssembler& out);

}  // namespace panonav::scenegen
