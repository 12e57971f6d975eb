// SPDX-License-Identifier: Apache-2.0
#include "furniture_placer.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "furniture_roles.hpp"
#include "mesh_builder.hpp"

namespace panonav::scenegen {
namespace {

constexpr double kPi = std::numbers::pi;

struct Corners {
  double x[4], y[4];
};

Corners corners(const Footprint& f) {
  const double c = std::cos(f.yaw), s = std::sin(f.yaw);
  const double hx[4] = {-f.w / 2, f.w / 2, f.w / 2, -f.w / 2};
  const double hy[4] = {-f.d / 2, -f.d / 2, f.d / 2, f.d / 2};
  Corners k{};
  for (int i = 0; i < 4; ++i) {
    k.x[i] = f.cx + c * hx[i] - s * hy[i];
    k.y[i] = f.cy + s * hx[i] + c * hy[i];
  }
  return k;
}

// Separating-axis test of two oriented rectangles grown by `margin`.
bool overlap(Footprint a, Footprint b, double margin) {
  a.w += 2 * margin;
  a.d += 2 * margin;
  const Corners ka = corners(a), kb = corners(b);
  for (const Footprint* f : {&a, &b}) {
    for (int axis = 0; axis < 2; ++axis) {
      const double ax = axis == 0 ? std::cos(f->yaw) : -std::sin(f->yaw);
      const double ay = axis == 0 ? std::sin(f->yaw) : std::cos(f->yaw);
      double a0 = 1e30, a1 = -1e30, b0 = 1e30, b1 = -1e30;
      for (int i = 0; i < 4; ++i) {
        const double pa = ka.x[i] * ax + ka.y[i] * ay, pb = kb.x[i] * ax + kb.y[i] * ay;
        a0 = std::min(a0, pa);
        a1 = std::max(a1, pa);
        b0 = std::min(b0, pb);
        b1 = std::max(b1, pb);
      }
      if (a1 <= b0 || b1 <= a0) return false;
    }
  }
  return true;
}

// Distance from (x, y) to the rectangle (0 inside).
double distance_to(const Footprint& f, double x, double y) {
  const double c = std::cos(f.yaw), s = std::sin(f.yaw);
  const double lx = c * (x - f.cx) + s * (y - f.cy), ly = -s * (x - f.cx) + c * (y - f.cy);
  const double dx = std::max(0.0, std::abs(lx) - f.w / 2),
               dy = std::max(0.0, std::abs(ly) - f.d / 2);
  return std::hypot(dx, dy);
}

// The yaw that turns a model's front (its -y) toward the unit direction (nx, ny).
double facing(double nx, double ny) {
  return std::atan2(nx, -ny);
}

class Placer {
 public:
  Placer(Rng& rng, const RoomPlan& plan, const AssetLibrary& lib,
         const std::vector<std::array<double, 3>>& keep_clear, SceneAssembler& out)
      : rng_(rng), plan_(plan), lib_(lib), clear_(keep_clear), out_(out) {
    roles_ = entries_by_role(lib.furniture());
    for (const Outline2& v : plan.outline) poly_.push_back({v.x, v.y});
    for (const Opening& o : plan.openings) {
      if (!o.door) continue;
      // A doorway needs a clear path into the room.
      const Outline2 a = plan.outline[static_cast<std::size_t>(o.wall)];
      const double len = wall_length(plan, o.wall);
      const Outline2 b = plan.outline[(static_cast<std::size_t>(o.wall) + 1) % plan.outline.size()];
      const double ux = (b.x - a.x) / len, uy = (b.y - a.y) / len;
      const Outline2 n = wall_inward(plan, o.wall);
      const double mid = (o.s0 + o.s1) / 2;
      blocked_.push_back({a.x + mid * ux + 0.6 * n.x, a.y + mid * uy + 0.6 * n.y, o.s1 - o.s0 + 0.3,
                          1.2, std::atan2(uy, ux), 0.0});
    }
  }

  bool any(Role r) const { return !roles_[static_cast<std::size_t>(r)].empty(); }

  std::size_t choose(Role r) {
    const auto& v = roles_[static_cast<std::size_t>(r)];
    return v[static_cast<std::size_t>(rng_.next() % v.size())];
  }

  // Places entry `e` with footprint `f` unless it collides; returns its index in `placed`.
  Result<int> place(std::size_t e, Footprint f, double elevation = 0.0, int parent = -1) {
    const FurnitureEntry& entry = lib_.furniture()[e];
    f.w = entry.width_m;
    f.d = entry.depth_m;
    f.top = elevation + entry.height_m;
    if (elevation <= 0.0 && !fits(f, parent)) return -1;
    auto model = lib_.load_furniture_shared(e);
    if (!model) {
      ++skipped_;  // a broken catalogue model costs this piece, not the scene
      return -1;
    }
    out_.place_model(**model, entry.name, entry.label, f.yaw, {f.cx, f.cy, elevation});
    result_.placed.push_back(std::string(label_name(entry.label)) + ":" + entry.name);
    if (elevation <= 0.0) result_.footprints.push_back(f);
    return static_cast<int>(result_.footprints.size()) - 1;
  }

  bool fits(const Footprint& f, int parent) const {
    const Corners k = corners(f);
    for (int i = 0; i < 4; ++i) {
      if (!inside_outline(poly_, k.x[i], k.y[i])) return false;
    }
    for (std::size_t i = 0; i < result_.footprints.size(); ++i) {
      if (static_cast<int>(i) != parent && overlap(f, result_.footprints[i], 0.03)) return false;
    }
    for (const Footprint& b : blocked_) {
      if (overlap(f, b, 0.0)) return false;
    }
    for (const auto& c : clear_) {
      if (distance_to(f, c[0], c[1]) < c[2]) return false;
    }
    return true;
  }

  // Back to a wall, facing into the room; not in front of a window it would rise above.
  Result<int> against_wall(std::size_t e) {
    const FurnitureEntry& entry = lib_.furniture()[e];
    const int walls = static_cast<int>(plan_.outline.size());
    for (int tries = 0; tries < 24; ++tries) {
      const int wall = rng_.integer(0, walls - 1);
      const double len = wall_length(plan_, wall);
      if (len < entry.width_m + 0.1) continue;
      const double s0 = rng_.uniform(0.05, len - entry.width_m - 0.05), s1 = s0 + entry.width_m;
      const bool under_window =
          std::any_of(plan_.openings.begin(), plan_.openings.end(), [&](const Opening& o) {
            return o.wall == wall && s0 < o.s1 && s1 > o.s0 && (o.door || entry.height_m > o.z0);
          });
      if (under_window) continue;
      const Outline2 a = plan_.outline[static_cast<std::size_t>(wall)];
      const Outline2 b = plan_.outline[(static_cast<std::size_t>(wall) + 1) % plan_.outline.size()];
      const double ux = (b.x - a.x) / len, uy = (b.y - a.y) / len;
      const Outline2 n = wall_inward(plan_, wall);
      const double mid = (s0 + s1) / 2, off = entry.depth_m / 2 + 0.02;
      Footprint f{
          a.x + mid * ux + off * n.x, a.y + mid * uy + off * n.y, 0, 0, facing(n.x, n.y), 0};
      auto r = place(e, f);
      if (!r || *r >= 0) return r;
    }
    return -1;
  }

  // Anywhere on the floor, squared with the room give or take a few degrees.
  Result<int> free_standing(std::size_t e, double jitter_deg = 12.0) {
    const Outline2 extent = room_extent(plan_);
    const double x1 = extent.x, y1 = extent.y;
    for (int tries = 0; tries < 24; ++tries) {
      const double yaw =
          rng_.integer(0, 3) * kPi / 2 + rng_.uniform(-jitter_deg, jitter_deg) * kPi / 180.0;
      Footprint f{rng_.uniform(0.3, x1 - 0.3), rng_.uniform(0.3, y1 - 0.3), 0, 0, yaw, 0};
      auto r = place(e, f);
      if (!r || *r >= 0) return r;
    }
    return -1;
  }

  // Chairs pulled up to the table's sides, each facing the table.
  Status chairs_around(int table, int count) {
    if (table < 0 || !any(Role::kChair)) return Status::ok();
    const Footprint t = result_.footprints[static_cast<std::size_t>(table)];
    const std::size_t chair = choose(Role::kChair);
    const FurnitureEntry& ce = lib_.furniture()[chair];
    const double c = std::cos(t.yaw), s = std::sin(t.yaw);
    const double off = ce.depth_m * 0.25;
    const double lx[4] = {0, 0, -(t.w / 2 + off), t.w / 2 + off};
    const double ly[4] = {-(t.d / 2 + off), t.d / 2 + off, 0, 0};
    for (int k = 0; k < 4 && count > 0; ++k) {
      const int side = (k + static_cast<int>(rng_.next() % 4)) % 4;
      const double px = t.cx + c * lx[side] - s * ly[side], py = t.cy + s * lx[side] + c * ly[side];
      const double len = std::hypot(t.cx - px, t.cy - py);
      Footprint f{px, py, 0, 0, facing((t.cx - px) / len, (t.cy - py) / len), 0};
      f.yaw += rng_.uniform(-0.25, 0.25);
      auto r = place(chair, f, 0.0, table);
      if (!r) return r.status();
      if (*r >= 0) --count;
    }
    return Status::ok();
  }

  // A rug: furniture may stand on it, so it takes no footprint; it must lie inside the room.
  Status rug() {
    if (!any(Role::kRug)) return Status::ok();
    const std::size_t e = choose(Role::kRug);
    const FurnitureEntry& entry = lib_.furniture()[e];
    const Outline2 extent = room_extent(plan_);
    const double x1 = extent.x, y1 = extent.y;
    for (int tries = 0; tries < 8; ++tries) {
      Footprint f{rng_.uniform(0.0, x1), rng_.uniform(0.0, y1),        entry.width_m,
                  entry.depth_m,         rng_.integer(0, 3) * kPi / 2, 0.0};
      const Corners k = corners(f);
      bool inside = true;
      for (int i = 0; i < 4; ++i) inside &= inside_outline(poly_, k.x[i], k.y[i]);
      if (!inside) continue;
      auto r = place(e, f, 0.002);  // just above the floor, so that the two never tie
      return r ? Status::ok() : r.status();
    }
    return Status::ok();
  }

  // Small things on a table or cabinet top.
  Status on_top(int parent, int count) {
    if (parent < 0 || !any(Role::kSmall)) return Status::ok();
    const Footprint p = result_.footprints[static_cast<std::size_t>(parent)];
    for (int k = 0; k < count; ++k) {
      const std::size_t e = choose(Role::kSmall);
      const FurnitureEntry& se = lib_.furniture()[e];
      if (se.width_m > p.w * 0.8 || se.depth_m > p.d * 0.8) continue;
      const double lx = rng_.uniform(-(p.w - se.width_m) / 2, (p.w - se.width_m) / 2);
      const double ly = rng_.uniform(-(p.d - se.depth_m) / 2, (p.d - se.depth_m) / 2);
      const double c = std::cos(p.yaw), s = std::sin(p.yaw);
      Footprint f{
          p.cx + c * lx - s * ly, p.cy + s * lx + c * ly, 0, 0, p.yaw + rng_.uniform(-kPi, kPi), 0};
      auto r = place(e, f, p.top, parent);
      if (!r) return r.status();
    }
    return Status::ok();
  }

  // `count` pieces of `role`, against a wall or free-standing; each may get things on top.
  Status some(Role role, int count, bool wall, int tops = 0) {
    if (!any(role)) return Status::ok();
    for (int k = 0; k < count; ++k) {
      auto r = wall ? against_wall(choose(role)) : free_standing(choose(role));
      if (!r) return r.status();
      if (tops > 0) {
        if (Status st = on_top(*r, rng_.integer(0, tops)); !st) return st;
      }
    }
    return Status::ok();
  }

  Status tables(Role role, int count, int chairs, bool wall) {
    if (!any(role)) return Status::ok();
    for (int k = 0; k < count; ++k) {
      auto t = wall && rng_.chance(0.5) ? against_wall(choose(role)) : free_standing(choose(role));
      if (!t) return t.status();
      if (Status st = chairs_around(*t, chairs); !st) return st;
      if (Status st = on_top(*t, rng_.integer(0, 3)); !st) return st;
    }
    return Status::ok();
  }

  FurnishResult take() { return std::move(result_); }
  Rng& rng() { return rng_; }

 private:
  Rng& rng_;
  const RoomPlan& plan_;
  const AssetLibrary& lib_;
  const std::vector<std::array<double, 3>>& clear_;
  SceneAssembler& out_;
  std::vector<std::vector<std::size_t>> roles_;
  std::vector<Vec2> poly_;
  std::vector<Footprint> blocked_;
  FurnishResult result_;
  int skipped_ = 0;
};

double floor_area(const RoomPlan& p) {
  double a = 0.0;
  const std::size_t n = p.outline.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Outline2& u = p.outline[i];
    const Outline2& v = p.outline[(i + 1) % n];
    a += u.x * v.y - v.x * u.y;
  }
  return std::abs(a) / 2;
}

}  // namespace

Result<FurnishResult> furnish_room(Rng& rng, const RoomPlan& plan, const AssetLibrary& lib,
                                   const std::vector<std::array<double, 3>>& keep_clear,
                                   SceneAssembler& out) {
  Placer p(rng, plan, lib, keep_clear, out);
  if (rng.chance(0.3)) {
    if (Status st = p.rug(); !st) return st;
  }
  const int big = std::clamp(static_cast<int>(floor_area(plan) / 6.0), 1, 6);
  const auto n = [&](int lo, int hi) { return rng.integer(lo, std::max(lo, hi)); };
  switch (plan.kind) {
    case RoomKind::kLiving:
      PANONAV_RETURN_IF_ERROR(p.some(Role::kSofa, n(1, 2), true));
      PANONAV_RETURN_IF_ERROR(p.tables(Role::kCoffeeTable, 1, 0, false));
      PANONAV_RETURN_IF_ERROR(p.some(Role::kChair, n(0, 2), false));
      PANONAV_RETURN_IF_ERROR(p.some(Role::kBookcase, n(0, 2), true));
      PANONAV_RETURN_IF_ERROR(p.some(Role::kCabinet, n(0, 2), true, 2));
      PANONAV_RETURN_IF_ERROR(p.tables(Role::kTable, n(0, 1), n(2, 4), false));
      break;
    case RoomKind::kOffice:
      PANONAV_RETURN_IF_ERROR(p.tables(Role::kTable, n(1, big + 2), 1, true));
      PANONAV_RETURN_IF_ERROR(p.some(Role::kBookcase, n(0, 3), true));
      PANONAV_RETURN_IF_ERROR(p.some(Role::kCabinet, n(0, 3), true, 2));
      PANONAV_RETURN_IF_ERROR(p.some(Role::kChair, n(0, 2), false));
      break;
    case RoomKind::kCorridor:
      PANONAV_RETURN_IF_ERROR(p.some(Role::kChair, n(0, 3), true));
      PANONAV_RETURN_IF_ERROR(p.some(Role::kCabinet, n(0, 1), true, 1));
      break;
    case RoomKind::kKitchen:
      PANONAV_RETURN_IF_ERROR(p.some(Role::kAppliance, n(1, 4), true, 2));
      PANONAV_RETURN_IF_ERROR(p.some(Role::kCabinet, n(0, 2), true, 2));
      PANONAV_RETURN_IF_ERROR(p.tables(Role::kTable, n(0, 1), n(2, 4), false));
      break;
    case RoomKind::kBedroom:
      PANONAV_RETURN_IF_ERROR(p.some(Role::kBed, 1, true));
      PANONAV_RETURN_IF_ERROR(p.some(Role::kCabinet, n(1, 3), true, 2));
      PANONAV_RETURN_IF_ERROR(p.tables(Role::kTable, n(0, 1), 1, true));
      PANONAV_RETURN_IF_ERROR(p.some(Role::kChair, n(0, 1), false));
      break;
  }
  PANONAV_RETURN_IF_ERROR(p.some(Role::kPlant, n(0, 3), rng.chance(0.7)));
  PANONAV_RETURN_IF_ERROR(p.some(Role::kFloorClutter, n(1, big + 4), rng.chance(0.5)));
  PANONAV_RETURN_IF_ERROR(p.some(Role::kPerson, rng.chance(0.35) ? n(1, 3) : 0, false, 0));
  return p.take();
}

}  // namespace panonav::scenegen
