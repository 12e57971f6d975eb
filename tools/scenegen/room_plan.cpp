// SPDX-License-Identifier: Apache-2.0
#include "room_plan.hpp"

#include <algorithm>
#include <cmath>

namespace panonav::scenegen {
namespace {

struct Size {
  double w0, w1, d0, d1;
};

// Floor sizes of the rooms of each kind, in metres (a corridor is narrow and long).
Size room_size(RoomKind kind) {
  switch (kind) {
    case RoomKind::kLiving:
      return {3.5, 8.0, 3.5, 7.0};
    case RoomKind::kOffice:
      return {3.5, 9.0, 3.0, 8.0};
    case RoomKind::kCorridor:
      return {1.3, 2.4, 4.5, 12.0};
    case RoomKind::kKitchen:
      return {2.4, 5.0, 2.4, 5.0};
    case RoomKind::kBedroom:
      return {2.8, 5.0, 2.8, 5.0};
  }
  return {3.0, 6.0, 3.0, 6.0};
}

bool overlaps(const std::vector<Opening>& existing, int wall, double s0, double s1) {
  return std::any_of(existing.begin(), existing.end(), [&](const Opening& o) {
    return o.wall == wall && s0 < o.s1 + 0.3 && s1 > o.s0 - 0.3;
  });
}

}  // namespace

const char* room_kind_name(RoomKind kind) {
  switch (kind) {
    case RoomKind::kLiving:
      return "living";
    case RoomKind::kOffice:
      return "office";
    case RoomKind::kCorridor:
      return "corridor";
    case RoomKind::kKitchen:
      return "kitchen";
    case RoomKind::kBedroom:
      return "bedroom";
  }
  return "room";
}

Outline2 room_extent(const RoomPlan& plan) {
  Outline2 e;
  for (const Outline2& v : plan.outline) {
    e.x = std::max(e.x, v.x);
    e.y = std::max(e.y, v.y);
  }
  return e;
}

double wall_length(const RoomPlan& plan, int wall) {
  const std::size_t n = plan.outline.size();
  const Outline2 a = plan.outline[static_cast<std::size_t>(wall) % n];
  const Outline2 b = plan.outline[(static_cast<std::size_t>(wall) + 1) % n];
  return std::hypot(b.x - a.x, b.y - a.y);
}

Outline2 wall_inward(const RoomPlan& plan, int wall) {
  const std::size_t n = plan.outline.size();
  const Outline2 a = plan.outline[static_cast<std::size_t>(wall) % n];
  const Outline2 b = plan.outline[(static_cast<std::size_t>(wall) + 1) % n];
  const double len = std::max(1e-9, std::hypot(b.x - a.x, b.y - a.y));
  return {-(b.y - a.y) / len, (b.x - a.x) / len};  // left of a->b
}

RoomPlan random_room_plan(Rng& rng, RoomKind kind) {
  RoomPlan p;
  p.kind = kind;
  const Size sz = room_size(kind);
  double w = rng.uniform(sz.w0, sz.w1), d = rng.uniform(sz.d0, sz.d1);
  if (kind == RoomKind::kCorridor && rng.chance(0.5)) std::swap(w, d);
  p.ceiling_height = rng.uniform(2.4, 3.2);
  p.wall_thickness = rng.uniform(0.08, 0.3);
  p.l_shaped = kind != RoomKind::kCorridor && w > 3.5 && d > 3.5 && rng.chance(0.3);
  if (p.l_shaped) {
    const double cw = rng.uniform(0.3, 0.5) * (w - 1.8);
    const double cd = rng.uniform(0.3, 0.5) * (d - 1.8);
    p.outline = {{0, 0}, {w, 0}, {w, d - cd}, {w - cw, d - cd}, {w - cw, d}, {0, d}};
  } else {
    p.outline = {{0, 0}, {w, 0}, {w, d}, {0, d}};
  }
  const int walls = static_cast<int>(p.outline.size());
  // Doors: one to three, most of them open onto a further room or corridor.
  const int doors = rng.integer(1, kind == RoomKind::kCorridor ? 4 : 2);
  for (int k = 0, tries = 0; k < doors && tries < 40; ++tries) {
    const int wall = rng.integer(0, walls - 1);
    const double len = wall_length(p, wall);
    const double width = rng.uniform(0.8, 1.0) * (rng.chance(0.15) ? 1.6 : 1.0);
    if (len < width + 0.4) continue;
    const double s0 = rng.uniform(0.2, len - width - 0.2);
    if (overlaps(p.openings, wall, s0, s0 + width)) continue;
    p.openings.push_back({wall, s0, s0 + width, 0.0,
                          std::min(p.ceiling_height - 0.2, rng.uniform(2.0, 2.2)), true,
                          rng.chance(0.7)});
    ++k;
  }
  // Windows: none in most corridors, up to four elsewhere.
  const int windows = kind == RoomKind::kCorridor ? (rng.chance(0.3) ? 1 : 0) : rng.integer(0, 4);
  for (int k = 0, tries = 0; k < windows && tries < 40; ++tries) {
    const int wall = rng.integer(0, walls - 1);
    const double len = wall_length(p, wall);
    const double width = rng.uniform(0.6, 2.6);
    if (len < width + 0.4) continue;
    const double s0 = rng.uniform(0.2, len - width - 0.2);
    if (overlaps(p.openings, wall, s0, s0 + width)) continue;
    const double sill = rng.chance(0.15) ? rng.uniform(0.0, 0.1) : rng.uniform(0.5, 1.1);
    const double top = std::min(p.ceiling_height - 0.15, sill + rng.uniform(1.0, 2.2));
    if (top - sill < 0.5) continue;
    p.openings.push_back({wall, s0, s0 + width, sill, top, false, false});
    ++k;
  }
  return p;
}

}  // namespace panonav::scenegen
