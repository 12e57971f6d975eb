// SPDX-License-Identifier: Apache-2.0
// Appends simple solids to a TriangleMesh: the room shell (floors, walls with openings), boxes
// and prisms. Texture coordinates are in metres divided by the material's texture size, so a
// parquet or a wallpaper keeps its real scale on any surface.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "triangle_scene.hpp"

namespace panonav::scenegen {

using V3 = std::array<double, 3>;

// A rectangle corner + a * ea + b * eb (a, b in [0, 1]), facing cross(ea, eb); texture
// coordinates |ea| / tex_m by |eb| / tex_m from (u0, v0).
void add_quad(TriangleMesh& m, const V3& corner, const V3& ea, const V3& eb, std::uint16_t material,
              double tex_m = 1.0, double u0 = 0.0, double v0 = 0.0);

// An axis-aligned box [lo, hi], faces outward (the bottom face only when `bottom`).
void add_box(TriangleMesh& m, const V3& lo, const V3& hi, std::uint16_t material,
             double tex_m = 1.0, bool bottom = true);

// A vertical prism of `sides` faces around (cx, cy) from z0 to z1, with top and bottom caps.
void add_prism(TriangleMesh& m, double cx, double cy, double radius, double z0, double z1,
               int sides, std::uint16_t material, double tex_m = 1.0);

struct Outline2 {
  double x = 0.0, y = 0.0;
};

// The inside of a rectilinear (axis-parallel edges) outline at height z, facing up when `up`.
void add_rectilinear_floor(TriangleMesh& m, const std::vector<Outline2>& outline, double z, bool up,
                           std::uint16_t material, double tex_m = 1.0);

// A hole in a wall: s along the wall from its first end, z from the floor.
struct WallOpening {
  double s0 = 0.0, s1 = 0.0, z0 = 0.0, z1 = 0.0;
};

// The wall from (a) to (b) and from z = 0 to `height`, facing left of a->b (inward for a
// counter-clockwise outline), with rectangular holes.
void add_wall(TriangleMesh& m, Outline2 a, Outline2 b, double height,
              const std::vector<WallOpening>& openings, std::uint16_t material, double tex_m = 1.0);

// Appends `src` to `dst` (same label and flags are the caller's business).
void append_mesh(TriangleMesh& dst, const TriangleMesh& src);

}  // namespace panonav::scenegen
