// SPDX-License-Identifier: Apache-2.0
#include "mesh_builder.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "scene.hpp"

namespace panonav::scenegen {
namespace {

std::uint32_t add_vertex(TriangleMesh& m, const V3& p, double u, double v) {
  const auto index = static_cast<std::uint32_t>(m.positions.size() / 3);
  for (double c : p) m.positions.push_back(static_cast<float>(c));
  m.uvs.push_back(static_cast<float>(u));
  m.uvs.push_back(static_cast<float>(v));
  return index;
}

void add_triangle(TriangleMesh& m, std::uint32_t a, std::uint32_t b, std::uint32_t c,
                  std::uint16_t material) {
  m.indices.insert(m.indices.end(), {a, b, c});
  m.materials.push_back(material);
}

double norm(const V3& v) {
  return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

V3 add(const V3& a, const V3& b) {
  return {a[0] + b[0], a[1] + b[1], a[2] + b[2]};
}

// Sorted distinct values.
std::vector<double> cuts(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  v.erase(
      std::unique(v.begin(), v.end(), [](double a, double b) { return std::abs(a - b) < 1e-9; }),
      v.end());
  return v;
}

}  // namespace

void add_quad(TriangleMesh& m, const V3& corner, const V3& ea, const V3& eb, std::uint16_t material,
              double tex_m, double u0, double v0) {
  const double su = norm(ea) / tex_m, sv = norm(eb) / tex_m;
  const std::uint32_t i0 = add_vertex(m, corner, u0, v0);
  const std::uint32_t i1 = add_vertex(m, add(corner, ea), u0 + su, v0);
  const std::uint32_t i2 = add_vertex(m, add(add(corner, ea), eb), u0 + su, v0 + sv);
  const std::uint32_t i3 = add_vertex(m, add(corner, eb), u0, v0 + sv);
  add_triangle(m, i0, i1, i2, material);
  add_triangle(m, i0, i2, i3, material);
}

void add_box(TriangleMesh& m, const V3& lo, const V3& hi, std::uint16_t material, double tex_m,
             bool bottom) {
  const double dx = hi[0] - lo[0], dy = hi[1] - lo[1], dz = hi[2] - lo[2];
  add_quad(m, lo, {dx, 0, 0}, {0, 0, dz}, material, tex_m);                      // y = lo
  add_quad(m, {hi[0], lo[1], lo[2]}, {0, dy, 0}, {0, 0, dz}, material, tex_m);   // x = hi
  add_quad(m, {hi[0], hi[1], lo[2]}, {-dx, 0, 0}, {0, 0, dz}, material, tex_m);  // y = hi
  add_quad(m, {lo[0], hi[1], lo[2]}, {0, -dy, 0}, {0, 0, dz}, material, tex_m);  // x = lo
  add_quad(m, {lo[0], lo[1], hi[2]}, {dx, 0, 0}, {0, dy, 0}, material, tex_m);   // top
  if (bottom) add_quad(m, lo, {0, dy, 0}, {dx, 0, 0}, material, tex_m);          // bottom
}

void add_prism(TriangleMesh& m, double cx, double cy, double radius, double z0, double z1,
               int sides, std::uint16_t material, double tex_m) {
  sides = std::max(3, sides);
  const double step = 2.0 * std::numbers::pi / sides;
  const double edge = 2.0 * radius * std::sin(step / 2);
  const std::uint32_t top = add_vertex(m, {cx, cy, z1}, 0.0, 0.0);
  const std::uint32_t bot = add_vertex(m, {cx, cy, z0}, 0.0, 0.0);
  for (int i = 0; i < sides; ++i) {
    const double a0 = i * step, a1 = (i + 1) * step;
    const V3 p0{cx + radius * std::cos(a0), cy + radius * std::sin(a0), z0};
    const V3 p1{cx + radius * std::cos(a1), cy + radius * std::sin(a1), z0};
    add_quad(m, p0, {p1[0] - p0[0], p1[1] - p0[1], 0.0}, {0.0, 0.0, z1 - z0}, material, tex_m,
             i * edge / tex_m, 0.0);
    const std::uint32_t t0 = add_vertex(m, {p0[0], p0[1], z1}, 0.0, 0.0);
    const std::uint32_t t1 = add_vertex(m, {p1[0], p1[1], z1}, 0.0, 0.0);
    add_triangle(m, top, t0, t1, material);
    const std::uint32_t b0 = add_vertex(m, p0, 0.0, 0.0);
    const std::uint32_t b1 = add_vertex(m, p1, 0.0, 0.0);
    add_triangle(m, bot, b1, b0, material);
  }
}

void add_rectilinear_floor(TriangleMesh& m, const std::vector<Outline2>& outline, double z, bool up,
                           std::uint16_t material, double tex_m) {
  // The distinct x and y of the corners cut the outline into rectangles wholly in or out.
  std::vector<double> xs, ys;
  std::vector<Vec2> poly;
  for (const Outline2& p : outline) {
    xs.push_back(p.x);
    ys.push_back(p.y);
    poly.push_back({p.x, p.y});
  }
  xs = cuts(xs);
  ys = cuts(ys);
  for (std::size_t i = 0; i + 1 < xs.size(); ++i) {
    for (std::size_t j = 0; j + 1 < ys.size(); ++j) {
      if (!inside_outline(poly, (xs[i] + xs[i + 1]) / 2, (ys[j] + ys[j + 1]) / 2)) continue;
      const double dx = xs[i + 1] - xs[i], dy = ys[j + 1] - ys[j];
      const V3 c{xs[i], ys[j], z};
      if (up) {
        add_quad(m, c, {dx, 0, 0}, {0, dy, 0}, material, tex_m, xs[i] / tex_m, ys[j] / tex_m);
      } else {
        add_quad(m, c, {0, dy, 0}, {dx, 0, 0}, material, tex_m, ys[j] / tex_m, xs[i] / tex_m);
      }
    }
  }
}

void add_wall(TriangleMesh& m, Outline2 a, Outline2 b, double height,
              const std::vector<WallOpening>& openings, std::uint16_t material, double tex_m) {
  const double len = std::hypot(b.x - a.x, b.y - a.y);
  if (len <= 0.0) return;
  const double ux = (b.x - a.x) / len, uy = (b.y - a.y) / len;
  std::vector<double> ss{0.0, len}, zs{0.0, height};
  for (const WallOpening& o : openings) {
    ss.insert(ss.end(), {std::clamp(o.s0, 0.0, len), std::clamp(o.s1, 0.0, len)});
    zs.insert(zs.end(), {std::clamp(o.z0, 0.0, height), std::clamp(o.z1, 0.0, height)});
  }
  ss = cuts(ss);
  zs = cuts(zs);
  for (std::size_t i = 0; i + 1 < ss.size(); ++i) {
    for (std::size_t j = 0; j + 1 < zs.size(); ++j) {
      const double sm = (ss[i] + ss[i + 1]) / 2, zm = (zs[j] + zs[j + 1]) / 2;
      const bool hole = std::any_of(openings.begin(), openings.end(), [&](const WallOpening& o) {
        return sm > o.s0 && sm < o.s1 && zm > o.z0 && zm < o.z1;
      });
      if (hole) continue;
      const double ds = ss[i + 1] - ss[i], dz = zs[j + 1] - zs[j];
      // From the far end back along the wall, then up: cross(ea, eb) points left of a->b.
      add_quad(m, {a.x + ss[i + 1] * ux, a.y + ss[i + 1] * uy, zs[j]}, {-ds * ux, -ds * uy, 0.0},
               {0.0, 0.0, dz}, material, tex_m, -ss[i + 1] / tex_m, zs[j] / tex_m);
    }
  }
}

void append_mesh(TriangleMesh& dst, const TriangleMesh& src) {
  const auto base = static_cast<std::uint32_t>(dst.positions.size() / 3);
  dst.positions.insert(dst.positions.end(), src.positions.begin(), src.positions.end());
  if (src.uvs.size() * 3 == src.positions.size() * 2) {
    dst.uvs.insert(dst.uvs.end(), src.uvs.begin(), src.uvs.end());
  } else {
    dst.uvs.resize(dst.positions.size() / 3 * 2, 0.0f);
  }
  for (std::uint32_t i : src.indices) dst.indices.push_back(base + i);
  dst.materials.insert(dst.materials.end(), src.materials.begin(), src.materials.end());
}

}  // namespace panonav::scenegen
