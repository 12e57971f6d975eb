// SPDX-License-Identifier: Apache-2.0
#include "render/bench/mesh_shapes.hpp"

#include <cmath>
#include <numbers>

namespace panonav::scenegen::bench {
namespace {

std::uint32_t add_vertex(TriangleMesh& mesh, float x, float y, float z) {
  const auto index = static_cast<std::uint32_t>(mesh.positions.size() / 3);
  mesh.positions.insert(mesh.positions.end(), {x, y, z});
  return index;
}

void add_triangle(TriangleMesh& mesh, std::uint32_t a, std::uint32_t b, std::uint32_t c,
                  std::uint16_t material) {
  mesh.indices.insert(mesh.indices.end(), {a, b, c});
  mesh.materials.push_back(material);
}

}  // namespace

void add_grid(TriangleMesh& mesh, const Point3& corner, const Point3& edge_a, const Point3& edge_b,
              int na, int nb, std::uint16_t material, bool uvs, float uv_scale_a,
              float uv_scale_b) {
  const std::uint32_t first = static_cast<std::uint32_t>(mesh.positions.size() / 3);
  for (int j = 0; j <= nb; ++j) {
    for (int i = 0; i <= na; ++i) {
      const float a = static_cast<float>(i) / na, b = static_cast<float>(j) / nb;
      add_vertex(mesh, corner[0] + a * edge_a[0] + b * edge_b[0],
                 corner[1] + a * edge_a[1] + b * edge_b[1],
                 corner[2] + a * edge_a[2] + b * edge_b[2]);
      if (uvs) mesh.uvs.insert(mesh.uvs.end(), {a * uv_scale_a, b * uv_scale_b});
    }
  }
  const auto at = [&](int i, int j) {
    return first + static_cast<std::uint32_t>(j * (na + 1) + i);
  };
  for (int j = 0; j < nb; ++j) {
    for (int i = 0; i < na; ++i) {
      // Counter-clockwise seen from the side cross(edge_a, edge_b) points to.
      add_triangle(mesh, at(i, j), at(i + 1, j), at(i + 1, j + 1), material);
      add_triangle(mesh, at(i, j), at(i + 1, j + 1), at(i, j + 1), material);
    }
  }
}

void add_box(TriangleMesh& mesh, const Point3& lo, const Point3& hi, std::uint16_t material,
             int cells) {
  const float dx = hi[0] - lo[0], dy = hi[1] - lo[1], dz = hi[2] - lo[2];
  // Each face with edges ordered so that their cross product points out of the box.
  add_grid(mesh, lo, {0, dy, 0}, {dx, 0, 0}, cells, cells, material);                     // -z
  add_grid(mesh, {lo[0], lo[1], hi[2]}, {dx, 0, 0}, {0, dy, 0}, cells, cells, material);  // +z
  add_grid(mesh, lo, {dx, 0, 0}, {0, 0, dz}, cells, cells, material);                     // -y
  add_grid(mesh, {lo[0], hi[1], lo[2]}, {0, 0, dz}, {dx, 0, 0}, cells, cells, material);  // +y
  add_grid(mesh, lo, {0, 0, dz}, {0, dy, 0}, cells, cells, material);                     // -x
  add_grid(mesh, {hi[0], lo[1], lo[2]}, {0, dy, 0}, {0, 0, dz}, cells, cells, material);  // +x
}

void add_cylinder(TriangleMesh& mesh, float cx, float cy, float radius, float z0, float z1,
                  std::uint16_t material, int segments, int rings) {
  const std::uint32_t first = static_cast<std::uint32_t>(mesh.positions.size() / 3);
  for (int r = 0; r <= rings; ++r) {
    const float z = z0 + (z1 - z0) * static_cast<float>(r) / rings;
    for (int s = 0; s < segments; ++s) {
      const double a = 2.0 * std::numbers::pi * s / segments;
      add_vertex(mesh, cx + radius * static_cast<float>(std::cos(a)),
                 cy + radius * static_cast<float>(std::sin(a)), z);
    }
  }
  const auto at = [&](int r, int s) {
    return first + static_cast<std::uint32_t>(r * segments + (s % segments));
  };
  for (int r = 0; r < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      add_triangle(mesh, at(r, s), at(r, s + 1), at(r + 1, s + 1), material);
      add_triangle(mesh, at(r, s), at(r + 1, s + 1), at(r + 1, s), material);
    }
  }
  const std::uint32_t bottom = add_vertex(mesh, cx, cy, z0);
  const std::uint32_t top = add_vertex(mesh, cx, cy, z1);
  for (int s = 0; s < segments; ++s) {
    add_triangle(mesh, bottom, at(0, s + 1), at(0, s), material);
    add_triangle(mesh, top, at(rings, s), at(rings, s + 1), material);
  }
}

TriangleMesh named_mesh(const char* name, Label label, bool obstacle) {
  TriangleMesh m;
  m.name = name;
  m.label = label;
  m.obstacle = obstacle;
  return m;
}

}  // namespace panonav::scenegen::bench
