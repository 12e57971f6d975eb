// SPDX-License-Identifier: Apache-2.0
// Triangle meshes of simple shapes, appended to a TriangleMesh: what the benchmark's room and
// the renderer's tests are built from. A mesh is given texture coordinates either for all its
// vertices or for none, so a shape with `uvs` must not share a mesh with one without.
#pragma once

#include <array>
#include <cstdint>

#include "triangle_scene.hpp"

namespace panonav::scenegen::bench {

using Point3 = std::array<float, 3>;

// The parallelogram corner + a * edge_a + b * edge_b as na x nb cells, facing
// cross(edge_a, edge_b); with `uvs`, (a, b) scaled by uv_scale are its texture coordinates.
void add_grid(TriangleMesh& mesh, const Point3& corner, const Point3& edge_a, const Point3& edge_b,
              int na, int nb, std::uint16_t material, bool uvs = false, float uv_scale_a = 1.0f,
              float uv_scale_b = 1.0f);

// An axis-aligned box, faces outward, each face `cells` x `cells`.
void add_box(TriangleMesh& mesh, const Point3& lo, const Point3& hi, std::uint16_t material,
             int cells = 1);

// A vertical cylinder with caps, `segments` around and `rings` up the side.
void add_cylinder(TriangleMesh& mesh, float cx, float cy, float radius, float z0, float z1,
                  std::uint16_t material, int segments = 24, int rings = 1);

// A mesh with a name and label, empty.
TriangleMesh named_mesh(const char* name, Label label, bool obstacle = true);

}  // namespace panonav::scenegen::bench
