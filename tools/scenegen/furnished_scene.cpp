// SPDX-License-Identifier: Apache-2.0
#include "furnished_scene.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "furniture_placer.hpp"
#include "mesh_builder.hpp"
#include "robot_body.hpp"
#include "room_shell.hpp"
#include "wall_decor.hpp"

namespace panonav::scenegen {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

double segment_distance(double px, double py, Outline2 a, Outline2 b) {
  const double sx = b.x - a.x, sy = b.y - a.y;
  const double len2 = sx * sx + sy * sy;
  const double k = len2 > 0 ? std::clamp(((px - a.x) * sx + (py - a.y) * sy) / len2, 0.0, 1.0) : 0;
  return std::hypot(px - a.x - k * sx, py - a.y - k * sy);
}

// A spot at least `clearance` from every wall.
bool camera_spot(Rng& rng, const RoomPlan& p, double clearance, double* x, double* y) {
  double x1 = 0.0, y1 = 0.0;
  std::vector<Vec2> poly;
  for (const Outline2& v : p.outline) {
    x1 = std::max(x1, v.x);
    y1 = std::max(y1, v.y);
    poly.push_back({v.x, v.y});
  }
  for (int tries = 0; tries < 200; ++tries) {
    const double cx = rng.uniform(0.0, x1), cy = rng.uniform(0.0, y1);
    if (!inside_outline(poly, cx, cy)) continue;
    bool ok = true;
    for (std::size_t i = 0; i < p.outline.size() && ok; ++i) {
      ok = segment_distance(cx, cy, p.outline[i], p.outline[(i + 1) % p.outline.size()]) >=
           clearance;
    }
    if (!ok) continue;
    *x = cx;
    *y = cy;
    return true;
  }
  return false;
}

// Whiteboards and pictures on walls, columns and ceiling beams: the classes no catalogue has.
std::vector<std::array<double, 3>> add_fixtures(Rng& rng, const RoomPlan& p, SceneAssembler& out) {
  std::vector<std::array<double, 3>> keep_clear;
  const bool work = p.kind == RoomKind::kOffice || p.kind == RoomKind::kCorridor;
  const int boards = rng.integer(0, work ? 2 : 1);
  const int walls = static_cast<int>(p.outline.size());
  SurfaceMaterial white;
  const float w = static_cast<float>(rng.uniform(0.75, 0.95));
  white.diffuse = {w, w, w};
  white.specular = 0.3f;
  const std::uint16_t board_mat = out.add_material(white);
  for (int k = 0; k < boards; ++k) {
    const int wall = rng.integer(0, walls - 1);
    const double len = wall_length(p, wall);
    const double bw = std::min(len - 0.4, rng.uniform(0.8, 2.4)), bh = rng.uniform(0.6, 1.2);
    if (bw < 0.5) continue;
    const double s0 = rng.uniform(0.2, len - bw - 0.2), z0 = rng.uniform(0.8, 1.1);
    const bool hit = std::any_of(p.openings.begin(), p.openings.end(), [&](const Opening& o) {
      return o.wall == wall && s0 < o.s1 + 0.1 && s0 + bw > o.s0 - 0.1;
    });
    if (hit || z0 + bh > p.ceiling_height - 0.1) continue;
    const Outline2 a = p.outline[static_cast<std::size_t>(wall)];
    const Outline2 b = p.outline[(static_cast<std::size_t>(wall) + 1) % p.outline.size()];
    const double ux = (b.x - a.x) / len, uy = (b.y - a.y) / len;
    const Outline2 n = wall_inward(p, wall);
    const double t = 0.02;
    const V3 c0{a.x + s0 * ux, a.y + s0 * uy, z0};
    const V3 c1{a.x + (s0 + bw) * ux + t * n.x, a.y + (s0 + bw) * uy + t * n.y, z0 + bh};
    add_box(out.add_mesh("board", kBoard, true),
            {std::min(c0[0], c1[0]), std::min(c0[1], c1[1]), z0},
            {std::max(c0[0], c1[0]), std::max(c0[1], c1[1]), z0 + bh}, board_mat);
  }
  SurfaceMaterial concrete;
  const float g = static_cast<float>(rng.uniform(0.5, 0.85));
  concrete.diffuse = {g, g, g * 0.97f};
  const std::uint16_t mat = out.add_material(concrete);
  const Outline2 extent = room_extent(p);
  const double x1 = extent.x, y1 = extent.y;
  // Columns in the corners of offices and corridors (where they are in real buildings).
  if (work && rng.chance(0.4)) {
    const double s = rng.uniform(0.25, 0.4);  // under the camera's 0.45 m from walls
    const Outline2 c = p.outline[static_cast<std::size_t>(rng.integer(0, walls - 1))];
    const double cx = c.x < x1 / 2 ? c.x : c.x - s, cy = c.y < y1 / 2 ? c.y : c.y - s;
    add_box(out.add_mesh("column", kColumn, true), {cx, cy, 0.0},
            {cx + s, cy + s, p.ceiling_height}, mat, 1.0, false);
    keep_clear.push_back({cx + s / 2, cy + s / 2, s * 0.75});
  }
  if (rng.chance(work ? 0.4 : 0.15)) {
    const double bh = rng.uniform(0.15, 0.4), bw = rng.uniform(0.15, 0.35);
    const double z0 = p.ceiling_height - bh;
    TriangleMesh& beam = out.add_mesh("beam", kBeam, true);
    if (rng.chance(0.5)) {
      const double y = rng.uniform(0.3, y1 - 0.3);
      add_box(beam, {0.0, y, z0}, {x1, y + bw, p.ceiling_height}, mat, 1.0, true);
    } else {
      const double x = rng.uniform(0.3, x1 - 0.3);
      add_box(beam, {x, 0.0, z0}, {x + bw, y1, p.ceiling_height}, mat, 1.0, true);
    }
  }
  return keep_clear;
}

}  // namespace

Result<FurnishedScene> furnished_scene(const AssetLibrary& lib, std::uint64_t seed) {
  Rng rng(seed);
  FurnishedScene fs;
  fs.scene.seed = seed;
  const auto kind = static_cast<RoomKind>(rng.integer(0, kRoomKinds - 1));
  fs.plan = random_room_plan(rng, kind);
  fs.scene.ceiling_height = fs.plan.ceiling_height;
  SceneAssembler out(fs.scene);
  auto mats = random_shell_materials(rng, lib, out);
  if (!mats) return mats.status();
  build_room_shell(rng, fs.plan, *mats, out);
  Camera& cam = fs.scene.camera;
  double cx = 0.0, cy = 0.0;
  if (!camera_spot(rng, fs.plan, 0.45, &cx, &cy)) {
    return Status(StatusCode::kInternal, "scene " + std::to_string(seed) + ": no camera spot");
  }
  cam.position = {cx, cy, rng.uniform(0.2, 1.6)};
  cam.yaw = rng.uniform(-std::numbers::pi, std::numbers::pi);
  cam.pitch = std::clamp(rng.uniform(-1.0, 1.0) * rng.uniform(0.0, 6.0), -6.0, 6.0) * kDeg;
  cam.roll = std::clamp(rng.uniform(-1.0, 1.0) * rng.uniform(0.0, 6.0), -6.0, 6.0) * kDeg;
  const RobotBody body = add_robot_body(rng, cam, out);
  fs.robot_radius = body.base_radius;
  std::vector<std::array<double, 3>> keep_clear = add_fixtures(rng, fs.plan, out);
  PANONAV_RETURN_IF_ERROR(add_wall_pictures(rng, fs.plan, lib, out));
  keep_clear.push_back({cx, cy, std::max(0.3, body.base_radius + 0.25)});
  auto furnished = furnish_room(rng, fs.plan, lib, keep_clear, out);
  if (!furnished) return furnished.status();
  fs.furniture = std::move(furnished->placed);
  return fs;
}

}  // namespace panonav::scenegen
