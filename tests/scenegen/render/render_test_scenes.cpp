// SPDX-License-Identifier: Apache-2.0
#include "render_test_scenes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "render/bench/mesh_shapes.hpp"

namespace panonav::scenegen::testing {
namespace {

using bench::add_box;
using bench::add_grid;
using bench::named_mesh;
using bench::Point3;

constexpr double kInf = std::numeric_limits<double>::infinity();

Point3 f3(double x, double y, double z) {
  return {static_cast<float>(x), static_cast<float>(y), static_cast<float>(z)};
}

// Ray and box by slabs: the entry distance, or +inf.
double box_entry(const Box& b, const std::array<double, 3>& o, const std::array<double, 3>& d) {
  double t0 = 0.0, t1 = kInf;
  for (int k = 0; k < 3; ++k) {
    if (d[k] == 0.0) {
      if (o[k] < b.lo[k] || o[k] > b.hi[k]) return kInf;
      continue;
    }
    double a = (b.lo[k] - o[k]) / d[k], c = (b.hi[k] - o[k]) / d[k];
    if (a > c) std::swap(a, c);
    t0 = std::max(t0, a);
    t1 = std::min(t1, c);
  }
  return t0 <= t1 && t0 > 0.0 ? t0 : kInf;
}

}  // namespace

TriangleScene triangles_of_box_room(const Scene& s) {
  TriangleScene t;
  t.seed = s.seed;
  t.camera = s.camera;
  t.ceiling_height = s.ceiling_height;
  t.materials.push_back(SurfaceMaterial{});
  const double w = s.outline[2].x, d = s.outline[2].y, h = s.ceiling_height;
  TriangleMesh floor = named_mesh("floor", kFloor, false);
  add_grid(floor, f3(0, 0, 0), f3(w, 0, 0), f3(0, d, 0), 4, 3, 0);
  TriangleMesh ceiling = named_mesh("ceiling", kCeiling, false);
  add_grid(ceiling, f3(0, 0, h), f3(0, d, 0), f3(w, 0, 0), 4, 3, 0);
  TriangleMesh walls = named_mesh("walls", kWall);
  add_grid(walls, f3(0, 0, 0), f3(0, 0, h), f3(w, 0, 0), 2, 5, 0);
  add_grid(walls, f3(w, 0, 0), f3(0, 0, h), f3(0, d, 0), 2, 5, 0);
  add_grid(walls, f3(w, d, 0), f3(0, 0, h), f3(-w, 0, 0), 2, 5, 0);
  add_grid(walls, f3(0, d, 0), f3(0, 0, h), f3(0, -d, 0), 2, 5, 0);
  t.meshes = {floor, ceiling, walls};
  for (const Box& b : s.boxes) {
    TriangleMesh m = named_mesh("box", b.label);
    add_box(m, f3(b.lo[0], b.lo[1], b.lo[2]), f3(b.hi[0], b.hi[1], b.hi[2]), 0, 2);
    t.meshes.push_back(std::move(m));
  }
  return t;
}

std::array<double, 3> pixel_direction(const Camera& c, int u, int v, int width, int height) {
  const double az = std::numbers::pi * (1.0 - 2.0 * (u + 0.5) / width);
  const double el = std::numbers::pi / 2 - std::numbers::pi * (v + 0.5) / height;
  const double x = std::cos(el) * std::cos(az), y = std::cos(el) * std::sin(az), z = std::sin(el);
  // Rz(yaw) Ry(pitch) Rx(roll), one rotation after another.
  const double y1 = std::cos(c.roll) * y - std::sin(c.roll) * z;
  const double z1 = std::sin(c.roll) * y + std::cos(c.roll) * z;
  const double x2 = std::cos(c.pitch) * x + std::sin(c.pitch) * z1;
  const double z2 = -std::sin(c.pitch) * x + std::cos(c.pitch) * z1;
  return {std::cos(c.yaw) * x2 - std::sin(c.yaw) * y1, std::sin(c.yaw) * x2 + std::cos(c.yaw) * y1,
          z2};
}

AnalyticHit analytic_hit(const Scene& s, const std::array<double, 3>& o,
                         const std::array<double, 3>& d) {
  const double lim[3] = {s.outline[2].x, s.outline[2].y, s.ceiling_height};
  AnalyticHit best{kInf, 0, kInf};
  const auto offer = [&](double t, int what) {
    if (!(t > 0.0)) return;
    if (t < best.t) {
      best.runner_up = best.t;
      best.t = t;
      best.what = what;
    } else if (t < best.runner_up) {
      best.runner_up = t;
    }
  };
  for (int k = 0; k < 3; ++k) {
    if (d[k] == 0.0) continue;
    // -1 - 2k: the face at 0 of axis k; -2 - 2k: the face at lim[k].
    offer(d[k] < 0 ? -o[k] / d[k] : (lim[k] - o[k]) / d[k], d[k] < 0 ? -1 - 2 * k : -2 - 2 * k);
  }
  for (std::size_t b = 0; b < s.boxes.size(); ++b) {
    offer(box_entry(s.boxes[b], o, d), static_cast<int>(b));
  }
  return best;
}

Label label_of(const Scene& s, const AnalyticHit& hit, const std::array<double, 3>&) {
  if (hit.what >= 0) return s.boxes[hit.what].label;
  if (hit.what == -5) return kFloor;
  if (hit.what == -6) return kCeiling;
  return kWall;
}

}  // namespace panonav::scenegen::testing
