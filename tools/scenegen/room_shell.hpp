// SPDX-License-Identifier: Apache-2.0
// The built part of a room: floor, ceiling and walls with their doors and windows (frames,
// reveals, panes showing the sky, door leaves), the rooms seen through open doors, and the
// ceiling lamps with the lights they and the windows give.
#pragma once

#include "assets/asset_library.hpp"
#include "rng.hpp"
#include "room_plan.hpp"
#include "scene_assembler.hpp"

namespace panonav::scenegen {

struct ShellMaterials {
  std::uint16_t floor = 0, wall = 0, ceiling = 0, frame = 0, door = 0, sky = 0, lamp = 0;
  double floor_tex_m = 1.0, wall_tex_m = 1.0, ceiling_tex_m = 1.0, door_tex_m = 1.0;
  std::array<float, 3> sky_radiance{1.0f, 1.0f, 1.0f};
};

// Random surface materials for the room, from the library's floor, wall and sky textures.
Result<ShellMaterials> random_shell_materials(Rng& rng, const AssetLibrary& lib,
                                              SceneAssembler& out);

// Builds the shell of `plan`. Doors planned open whose further room would overlap this one are
// closed, so `plan` may change.
void build_room_shell(Rng& rng, RoomPlan& plan, const ShellMaterials& mats, SceneAssembler& out);

}  // namespace panonav::scenegen
