// SPDX-License-Identifier: Apache-2.0
#include "room_shell.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace panonav::scenegen {
namespace {

struct Frame {
  Outline2 a, u, n;  // wall start, unit along the wall, unit inward
};

Frame wall_frame(const RoomPlan& p, int wall) {
  const std::size_t k = p.outline.size();
  const Outline2 a = p.outline[static_cast<std::size_t>(wall) % k];
  const Outline2 b = p.outline[(static_cast<std::size_t>(wall) + 1) % k];
  const double len = std::max(1e-9, std::hypot(b.x - a.x, b.y - a.y));
  return {a, {(b.x - a.x) / len, (b.y - a.y) / len}, wall_inward(p, wall)};
}

// The point at s along the wall, `out` metres behind its inner face, at height z.
V3 at(const Frame& f, double s, double out, double z) {
  return {f.a.x + s * f.u.x - out * f.n.x, f.a.y + s * f.u.y - out * f.n.y, z};
}

V3 along(const Frame& f, double d) {
  return {d * f.u.x, d * f.u.y, 0.0};
}
V3 outward(const Frame& f, double d) {
  return {-d * f.n.x, -d * f.n.y, 0.0};
}
V3 up(double d) {
  return {0.0, 0.0, d};
}

float channel(Rng& rng, double lo, double hi) {
  return static_cast<float>(rng.uniform(lo, hi));
}

SurfaceMaterial paint(Rng& rng, std::array<float, 3> base, double spread) {
  SurfaceMaterial m;
  for (int c = 0; c < 3; ++c) {
    m.diffuse[c] = std::clamp(base[c] + channel(rng, -spread, spread), 0.03f, 0.95f);
  }
  return m;
}

// The sides of the hole through a wall of thickness t (the reveals a camera sees in a doorway).
void add_reveals(TriangleMesh& m, const Frame& f, const Opening& o, double t, std::uint16_t mat) {
  const double w = o.s1 - o.s0, h = o.z1 - o.z0;
  add_quad(m, at(f, o.s0, 0.0, o.z0), outward(f, t), up(h), mat);       // left side
  add_quad(m, at(f, o.s1, t, o.z0), outward(f, -t), up(h), mat);        // right side
  add_quad(m, at(f, o.s0, t, o.z1), outward(f, -t), along(f, w), mat);  // lintel
  if (o.z0 > 0.0) add_quad(m, at(f, o.s0, 0.0, o.z0), outward(f, t), along(f, w), mat);  // sill
}

void add_window(Rng& rng, const Frame& f, const Opening& o, double t, const ShellMaterials& mats,
                SceneAssembler& out) {
  const double w = o.s1 - o.s0, h = o.z1 - o.z0;
  const double pane_at = t * rng.uniform(0.3, 0.9);
  // The pane shows the sky (emissive, textured) and is what the robot would bump into.
  TriangleMesh& pane = out.add_mesh("window pane", kWindow, true);
  add_quad(pane, at(f, o.s0, pane_at, o.z0), along(f, w), up(h), mats.sky, std::max(w, h));
  TriangleMesh& frame = out.add_mesh("window frame", kWindow, true);
  const double bar = rng.uniform(0.03, 0.07), depth = rng.uniform(0.04, 0.08);
  const double d0 = pane_at - depth / 2;
  const auto bar_box = [&](double s0, double s1, double z0, double z1) {
    const V3 p0 = at(f, s0, d0, z0), p1 = at(f, s1, d0 + depth, z1);
    add_box(frame, {std::min(p0[0], p1[0]), std::min(p0[1], p1[1]), z0},
            {std::max(p0[0], p1[0]), std::max(p0[1], p1[1]), z1}, mats.frame);
  };
  bar_box(o.s0, o.s0 + bar, o.z0, o.z1);
  bar_box(o.s1 - bar, o.s1, o.z0, o.z1);
  bar_box(o.s0, o.s1, o.z0, o.z0 + bar);
  bar_box(o.s0, o.s1, o.z1 - bar, o.z1);
  const int mullions = w > 1.2 ? rng.integer(1, 3) : rng.integer(0, 1);
  for (int k = 1; k <= mullions; ++k) {
    const double s = o.s0 + w * k / (mullions + 1);
    bar_box(s - bar / 2, s + bar / 2, o.z0, o.z1);
  }
  if (rng.chance(0.5)) bar_box(o.s0, o.s1, o.z0 + h * 0.6 - bar / 2, o.z0 + h * 0.6 + bar / 2);
  // The sky seen through the pane lights the room: an emitter facing inward.
  AreaLight light;
  const V3 c = at(f, o.s1, pane_at - 0.01, o.z0);
  const V3 ea = along(f, -w), eb = up(h);
  light.corner = {static_cast<float>(c[0]), static_cast<float>(c[1]), static_cast<float>(c[2])};
  light.edge_a = {static_cast<float>(ea[0]), static_cast<float>(ea[1]), 0.0f};
  light.edge_b = {0.0f, 0.0f, static_cast<float>(eb[2])};
  light.radiance = mats.sky_radiance;
  out.add_light(light);
}

// A rectangle [x0, x1] x [y0, y1] that must stay clear of the room's own floor.
bool overlaps_room(const RoomPlan& p, double x0, double y0, double x1, double y1) {
  std::vector<Vec2> poly;
  for (const Outline2& v : p.outline) poly.push_back({v.x, v.y});
  for (int i = 0; i <= 8; ++i) {
    for (int j = 0; j <= 8; ++j) {
      const double x = x0 + (x1 - x0) * i / 8, y = y0 + (y1 - y0) * j / 8;
      if (inside_outline(poly, x, y)) return true;
    }
  }
  return false;
}

// The room behind an open door: a box beyond the wall, lit, with a floor and ceiling.
bool add_room_behind(Rng& rng, const RoomPlan& p, const Frame& f, const Opening& o, double t,
                     const ShellMaterials& mats, SceneAssembler& out) {
  const double depth = rng.uniform(1.5, 5.0), half = rng.uniform(1.0, 3.0);
  const double mid = (o.s0 + o.s1) / 2;
  const V3 c0 = at(f, mid - half, t, 0.0), c1 = at(f, mid + half, t + depth, 0.0);
  const double x0 = std::min(c0[0], c1[0]), x1 = std::max(c0[0], c1[0]);
  const double y0 = std::min(c0[1], c1[1]), y1 = std::max(c0[1], c1[1]);
  if (overlaps_room(p, x0 + 0.01, y0 + 0.01, x1 - 0.01, y1 - 0.01)) return false;
  const double h = p.ceiling_height;
  std::vector<Outline2> box{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  add_rectilinear_floor(out.add_mesh("next room floor", kFloor, false), box, 0.0, true, mats.floor,
                        mats.floor_tex_m);
  add_rectilinear_floor(out.add_mesh("next room ceiling", kCeiling, false), box, h, false,
                        mats.ceiling, mats.ceiling_tex_m);
  TriangleMesh& walls = out.add_mesh("next room walls", kWall, true);
  for (int i = 0; i < 4; ++i) {
    add_wall(walls, box[static_cast<std::size_t>(i)], box[static_cast<std::size_t>((i + 1) % 4)], h,
             {}, mats.wall, mats.wall_tex_m);
  }
  AreaLight light;
  const float cx = static_cast<float>((x0 + x1) / 2), cy = static_cast<float>((y0 + y1) / 2);
  light.corner = {cx - 0.2f, cy - 0.2f, static_cast<float>(h - 0.02)};
  light.edge_a = {0.0f, 0.4f, 0.0f};
  light.edge_b = {0.4f, 0.0f, 0.0f};  // faces down
  const float power = channel(rng, 2.0, 12.0);
  light.radiance = {power, power * 0.95f, power * 0.85f};
  out.add_light(light);
  return true;
}

void add_door(Rng& rng, const RoomPlan& p, const Frame& f, const Opening& o, double t,
              const ShellMaterials& mats, SceneAssembler& out) {
  const double w = o.s1 - o.s0, h = o.z1 - o.z0;
  TriangleMesh& casing = out.add_mesh("door casing", kDoor, true);
  const double cw = rng.uniform(0.04, 0.1), cd = 0.015;
  const auto casing_box = [&](double s0, double s1, double z0, double z1) {
    const V3 p0 = at(f, s0, -cd, z0), p1 = at(f, s1, 0.0, z1);
    add_box(casing, {std::min(p0[0], p1[0]), std::min(p0[1], p1[1]), z0},
            {std::max(p0[0], p1[0]), std::max(p0[1], p1[1]), z1}, mats.frame);
  };
  casing_box(o.s0 - cw, o.s0, 0.0, o.z1 + cw);
  casing_box(o.s1, o.s1 + cw, 0.0, o.z1 + cw);
  casing_box(o.s0, o.s1, o.z1, o.z1 + cw);
  TriangleMesh& leaf = out.add_mesh("door leaf", kDoor, true);
  const double lt = 0.04;
  if (!o.open) {
    const V3 p0 = at(f, o.s0, t / 2 - lt / 2, 0.0), p1 = at(f, o.s1, t / 2 + lt / 2, h);
    add_box(leaf, {std::min(p0[0], p1[0]), std::min(p0[1], p1[1]), 0.0},
            {std::max(p0[0], p1[0]), std::max(p0[1], p1[1]), h}, mats.door, mats.door_tex_m);
    return;
  }
  // Open: the leaf turned about its hinge into the room behind.
  const double swing = rng.uniform(60.0, 100.0) * std::numbers::pi / 180.0;
  const V3 hinge = at(f, o.s0, t, 0.0);
  const double dx = std::cos(swing), dy = std::sin(swing);  // in (along, outward) coordinates
  const V3 dir{dx * f.u.x - dy * f.n.x, dx * f.u.y - dy * f.n.y, 0.0};
  const V3 nrm{-dir[1] * lt, dir[0] * lt, 0.0};
  add_quad(leaf, hinge, {dir[0] * w, dir[1] * w, 0.0}, up(h), mats.door, mats.door_tex_m);
  add_quad(leaf, {hinge[0] + nrm[0], hinge[1] + nrm[1], 0.0}, up(h), {dir[0] * w, dir[1] * w, 0.0},
           mats.door, mats.door_tex_m);
  (void)p;
}

void add_lamps(Rng& rng, const RoomPlan& p, const ShellMaterials& mats, SceneAssembler& out) {
  const Outline2 extent = room_extent(p);
  const double x1 = extent.x, y1 = extent.y;
  std::vector<Vec2> poly;
  for (const Outline2& v : p.outline) poly.push_back({v.x, v.y});
  const int lamps = rng.integer(1, std::clamp(static_cast<int>(x1 * y1 / 6.0), 1, 6));
  const bool panels = rng.chance(0.5);
  const float warm = channel(rng, 0.75, 1.0);
  const float power = channel(rng, 3.0, 20.0) * (panels ? 1.0f : 4.0f);
  for (int k = 0, tries = 0; k < lamps && tries < 30; ++tries) {
    const double x = rng.uniform(0.5, x1 - 0.5), y = rng.uniform(0.5, y1 - 0.5);
    if (!inside_outline(poly, x, y)) continue;
    const double a = panels ? rng.uniform(0.3, 1.2) : rng.uniform(0.12, 0.25);
    const double b = panels ? rng.uniform(0.3, 0.6) : a;
    const double z = p.ceiling_height - 0.01;
    add_quad(out.add_mesh("lamp", kCeiling, false), {x - a / 2, y - b / 2, z}, {0, b, 0}, {a, 0, 0},
             mats.lamp);
    AreaLight light;
    light.corner = {static_cast<float>(x - a / 2), static_cast<float>(y - b / 2),
                    static_cast<float>(z - 0.005)};
    light.edge_a = {0.0f, static_cast<float>(b), 0.0f};
    light.edge_b = {static_cast<float>(a), 0.0f, 0.0f};
    light.radiance = {power, power * (0.5f + 0.5f * warm), power * warm};
    out.add_light(light);
    ++k;
  }
}

}  // namespace

Result<ShellMaterials> random_shell_materials(Rng& rng, const AssetLibrary& lib,
                                              SceneAssembler& out) {
  ShellMaterials m;
  const auto textured = [&](SurfaceKind kind, std::array<float, 3> tint, double spread,
                            double* size_m) -> Result<SurfaceMaterial> {
    SurfaceMaterial s = paint(rng, tint, spread);
    const std::size_t count = lib.surface_texture_count(kind);
    if (count == 0) return s;
    double size = 1.0;
    auto tex = lib.load_surface_texture(kind, static_cast<std::size_t>(rng.next() % count), &size);
    if (!tex) return tex.status();
    s.texture = out.add_texture(std::move(*tex));
    *size_m = size > 0.0 ? size * rng.uniform(0.7, 1.4) : rng.uniform(0.3, 1.5);
    return s;
  };
  auto floor = textured(SurfaceKind::kFloor, {0.85f, 0.85f, 0.85f}, 0.15, &m.floor_tex_m);
  if (!floor) return floor.status();
  m.floor = out.add_material(*floor);
  SurfaceMaterial wall = paint(rng, {0.78f, 0.75f, 0.7f}, 0.2);
  if (rng.chance(0.4)) {
    auto tw = textured(SurfaceKind::kWall, {0.9f, 0.9f, 0.9f}, 0.1, &m.wall_tex_m);
    if (!tw) return tw.status();
    wall = *tw;
  }
  m.wall = out.add_material(wall);
  m.ceiling = out.add_material(paint(rng, {0.88f, 0.88f, 0.86f}, 0.06));
  m.frame = out.add_material(rng.chance(0.6) ? paint(rng, {0.85f, 0.85f, 0.85f}, 0.1)
                                             : paint(rng, {0.35f, 0.25f, 0.18f}, 0.1));
  auto door = textured(SurfaceKind::kAny, {0.7f, 0.6f, 0.5f}, 0.2, &m.door_tex_m);
  if (!door) return door.status();
  m.door = out.add_material(rng.chance(0.5) ? *door : paint(rng, {0.6f, 0.5f, 0.4f}, 0.3));
  const float sky = channel(rng, 2.0, 12.0);
  m.sky_radiance = {sky * channel(rng, 0.8, 1.0), sky * channel(rng, 0.9, 1.0), sky};
  double sky_size = 1.0;
  auto sky_mat = textured(SurfaceKind::kSky, {1.0f, 1.0f, 1.0f}, 0.0, &sky_size);
  if (!sky_mat) return sky_mat.status();
  sky_mat->diffuse = {0.0f, 0.0f, 0.0f};
  sky_mat->emission = m.sky_radiance;  // times the sky picture where there is one
  m.sky = out.add_material(*sky_mat);
  SurfaceMaterial lamp;
  lamp.diffuse = {0.9f, 0.9f, 0.9f};
  lamp.emission = {6.0f, 6.0f, 5.5f};
  m.lamp = out.add_material(lamp);
  return m;
}

void build_room_shell(Rng& rng, RoomPlan& plan, const ShellMaterials& mats, SceneAssembler& out) {
  const double t = plan.wall_thickness;
  add_rectilinear_floor(out.add_mesh("floor", kFloor, false), plan.outline, 0.0, true, mats.floor,
                        mats.floor_tex_m);
  add_rectilinear_floor(out.add_mesh("ceiling", kCeiling, false), plan.outline, plan.ceiling_height,
                        false, mats.ceiling, mats.ceiling_tex_m);
  const int walls = static_cast<int>(plan.outline.size());
  TriangleMesh* wall_mesh = &out.add_mesh("walls", kWall, true);
  for (int i = 0; i < walls; ++i) {
    std::vector<WallOpening> holes;
    for (const Opening& o : plan.openings) {
      if (o.wall == i) holes.push_back({o.s0, o.s1, o.z0, o.z1});
    }
    add_wall(*wall_mesh, plan.outline[static_cast<std::size_t>(i)],
             plan.outline[static_cast<std::size_t>((i + 1) % walls)], plan.ceiling_height, holes,
             mats.wall, mats.wall_tex_m);
  }
  for (Opening& o : plan.openings) {
    const Frame f = wall_frame(plan, o.wall);
    add_reveals(out.add_mesh("reveal", kWall, true), f, o, t, mats.wall);
    if (!o.door) {
      add_window(rng, f, o, t, mats, out);
      continue;
    }
    if (o.open && !add_room_behind(rng, plan, f, o, t, mats, out)) o.open = false;
    add_door(rng, plan, f, o, t, mats, out);
  }
  add_lamps(rng, plan, mats, out);
}

}  // namespace panonav::scenegen
