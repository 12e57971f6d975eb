// SPDX-License-Identifier: Apache-2.0
#include "scene_mesh.hpp"

#include <cmath>

#include "mesh_builder.hpp"

namespace panonav::scenegen {
namespace {

std::uint16_t material_of(TriangleScene& t, const Material& m) {
  SurfaceMaterial s;
  s.diffuse = m.colour;
  t.materials.push_back(s);
  return static_cast<std::uint16_t>(t.materials.size() - 1);
}

TriangleMesh& new_mesh(TriangleScene& t, const char* name, Label label, bool obstacle) {
  TriangleMesh& m = t.meshes.emplace_back();
  m.name = name;
  m.label = label;
  m.obstacle = obstacle;
  return m;
}

}  // namespace

TriangleScene scene_to_triangles(const Scene& s, int cylinder_sides) {
  TriangleScene t;
  t.seed = s.seed;
  t.ceiling_height = s.ceiling_height;
  t.camera = s.camera;
  std::vector<Outline2> outline;
  for (const Vec2& v : s.outline) outline.push_back({v.x, v.y});
  add_rectilinear_floor(new_mesh(t, "floor", kFloor, false), outline, 0.0, true,
                        material_of(t, s.floor_material));
  add_rectilinear_floor(new_mesh(t, "ceiling", kCeiling, false), outline, s.ceiling_height, false,
                        material_of(t, s.ceiling_material));
  const std::uint16_t wall = material_of(t, s.wall_material);
  TriangleMesh& walls = new_mesh(t, "walls", kWall, true);
  for (std::size_t i = 0; i < outline.size(); ++i) {
    add_wall(walls, outline[i], outline[(i + 1) % outline.size()], s.ceiling_height, {}, wall);
  }
  for (const WallPatch& p : s.patches) {
    // 1 mm in front of its wall so that it is drawn over it; not an obstacle, as the wall behind
    // it is (the closed-form sectors count the wall alone).
    const Vec2 a = s.outline[static_cast<std::size_t>(p.wall)];
    const Vec2 b = s.outline[(static_cast<std::size_t>(p.wall) + 1) % s.outline.size()];
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    const double ux = (b.x - a.x) / len, uy = (b.y - a.y) / len;
    const double nx = -uy * 1e-3, ny = ux * 1e-3;
    TriangleMesh& m = new_mesh(t, "patch", p.label, false);
    add_quad(m, {a.x + p.s1 * ux + nx, a.y + p.s1 * uy + ny, p.z0},
             {(p.s0 - p.s1) * ux, (p.s0 - p.s1) * uy, 0.0}, {0.0, 0.0, p.z1 - p.z0},
             material_of(t, p.material));
  }
  for (const Box& b : s.boxes) {
    add_box(new_mesh(t, "box", b.label, true), b.lo, b.hi, material_of(t, b.material));
  }
  for (const Cylinder& c : s.cylinders) {
    // Circumscribed so that the prism's faces touch the circle where the exact sectors do.
    const double r = c.radius / std::cos(3.141592653589793 / cylinder_sides);
    add_prism(new_mesh(t, "cylinder", c.label, true), c.cx, c.cy, r, c.z0, c.z1, cylinder_sides,
              material_of(t, c.material));
  }
  return t;
}

}  // namespace panonav::scenegen
