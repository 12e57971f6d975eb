// SPDX-License-Identifier: Apache-2.0
// Pictures and posters on the walls: real walls are seldom bare, and a network that has only
// seen bare walls takes any wall with something on it for furniture.
#pragma once

#include "assets/asset_library.hpp"
#include "rng.hpp"
#include "room_plan.hpp"
#include "scene_assembler.hpp"

namespace panonav::scenegen {

// Zero to six framed pictures (textured from the library's patterns, or plain prints), above
// furniture height and clear of doors and windows; labelled clutter, as in Stanford2D3D.
Status add_wall_pictures(Rng& rng, const RoomPlan& plan, const AssetLibrary& lib,
                         SceneAssembler& out);

}  // namespace panonav::scenegen
