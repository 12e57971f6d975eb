// SPDX-License-Identifier: Apache-2.0
// The layout of a furnished room before anything is built: its kind, outline, height, wall
// thickness and the doors and windows cut into its walls.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mesh_builder.hpp"
#include "rng.hpp"

namespace panonav::scenegen {

enum class RoomKind : std::uint8_t { kLiving, kOffice, kCorridor, kKitchen, kBedroom };
inline constexpr int kRoomKinds = 5;

const char* room_kind_name(RoomKind kind);  // "living", "office", ...

struct Opening {
  int wall = 0;  // outline edge i runs from outline[i] to outline[i + 1]
  double s0 = 0.0, s1 = 0.0, z0 = 0.0, z1 = 0.0;
  bool door = false;  // else a window
  bool open = false;  // a door whose opening shows the room behind it
};

struct RoomPlan {
  RoomKind kind = RoomKind::kLiving;
  bool l_shaped = false;
  std::vector<Outline2> outline;  // counter-clockwise seen from above
  double ceiling_height = 2.6;
  double wall_thickness = 0.12;
  std::vector<Opening> openings;
};

RoomPlan random_room_plan(Rng& rng, RoomKind kind);

// The largest x and y of the outline (its corners lie in [0, x] x [0, y]).
Outline2 room_extent(const RoomPlan& plan);

// Length of outline edge i and its inward unit normal.
double wall_length(const RoomPlan& plan, int wall);
Outline2 wall_inward(const RoomPlan& plan, int wall);

}  // namespace panonav::scenegen
