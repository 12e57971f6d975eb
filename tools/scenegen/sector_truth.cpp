// SPDX-License-Identifier: Apache-2.0
#include "sector_truth.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace panonav::scenegen {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTwoPi = 2.0 * std::numbers::pi;

// An azimuth interval [a0, a0 + width) with width <= pi / 2, so that its intersection with any
// convex shape is convex and the nearest point lies at the shape's own nearest point or on one of
// the two bounding rays.
struct Wedge {
  double a0 = 0.0;
  double width = 0.0;

  bool contains(double x, double y) const {
    double a = std::atan2(y, x) - a0;
    a -= kTwoPi * std::floor(a / kTwoPi);
    return a < width;
  }
};

// Distance along the ray at angle `a` to segment PQ, or inf when the ray misses it.
double ray_segment(double a, Vec2 p, Vec2 q) {
  const double ex = std::cos(a), ey = std::sin(a);
  const double sx = q.x - p.x, sy = q.y - p.y;
  const double den = ex * sy - ey * sx;
  if (std::abs(den) < 1e-12) return kInf;  // parallel: the endpoints are tested on their own
  const double t = (p.x * sy - p.y * sx) / den;
  const double u = (p.x * ey - p.y * ex) / den;
  if (t < 0.0 || u < 0.0 || u > 1.0) return kInf;
  return t;
}

double segment_in_wedge(const Wedge& w, Vec2 p, Vec2 q) {
  double best = kInf;
  const double sx = q.x - p.x, sy = q.y - p.y;
  const double len2 = sx * sx + sy * sy;
  const double k = len2 > 0.0 ? std::clamp(-(p.x * sx + p.y * sy) / len2, 0.0, 1.0) : 0.0;
  const double cx = p.x + k * sx, cy = p.y + k * sy;
  if (w.contains(cx, cy)) best = std::hypot(cx, cy);
  for (const Vec2& e : {p, q}) {
    if (w.contains(e.x, e.y)) best = std::min(best, std::hypot(e.x, e.y));
  }
  best = std::min(best, ray_segment(w.a0, p, q));
  best = std::min(best, ray_segment(w.a0 + w.width, p, q));
  return best;
}

double circle_in_wedge(const Wedge& w, double cx, double cy, double r) {
  const double dc = std::hypot(cx, cy);
  if (dc <= r) return 0.0;
  if (w.contains(cx, cy)) return dc - r;
  double best = kInf;
  for (double a : {w.a0, w.a0 + w.width}) {
    const double ec = std::cos(a) * cx + std::sin(a) * cy;
    const double disc = ec * ec - dc * dc + r * r;
    if (disc < 0.0) continue;
    const double t = ec - std::sqrt(disc);
    if (t >= 0.0) best = std::min(best, t);
  }
  return best;
}

bool in_band(double z0, double z1, const SectorTruthOptions& o) {
  return z1 >= o.min_obstacle_height_m && z0 <= o.robot_height_m;
}

// Nearest obstacle point in `w`, coordinates relative to the robot's axis (world orientation).
double nearest_in_wedge(const Scene& s, double ox, double oy, const Wedge& w,
                        const SectorTruthOptions& o) {
  double best = kInf;
  const auto rel = [&](Vec2 v) { return Vec2{v.x - ox, v.y - oy}; };
  if (in_band(0.0, s.ceiling_height, o)) {
    const std::size_t n = s.outline.size();
    for (std::size_t i = 0; i < n; ++i) {
      best = std::min(best, segment_in_wedge(w, rel(s.outline[i]), rel(s.outline[(i + 1) % n])));
    }
  }
  for (const Box& b : s.boxes) {
    if (!in_band(b.lo[2], b.hi[2], o)) continue;
    if (ox > b.lo[0] && ox < b.hi[0] && oy > b.lo[1] && oy < b.hi[1]) return 0.0;
    const Vec2 c[4] = {rel({b.lo[0], b.lo[1]}), rel({b.hi[0], b.lo[1]}), rel({b.hi[0], b.hi[1]}),
                       rel({b.lo[0], b.hi[1]})};
    for (int i = 0; i < 4; ++i) best = std::min(best, segment_in_wedge(w, c[i], c[(i + 1) % 4]));
  }
  for (const Cylinder& c : s.cylinders) {
    if (!in_band(c.z0, c.z1, o)) continue;
    best = std::min(best, circle_in_wedge(w, c.cx - ox, c.cy - oy, c.radius));
  }
  return best;
}

}  // namespace

std::vector<SectorTruth> exact_sectors(const Scene& scene, const SectorTruthOptions& options) {
  const int n = std::max(1, options.sectors);
  const double step = kTwoPi / n;
  // Wider sectors are split so that every piece stays convex (see Wedge).
  const int pieces = static_cast<int>(std::ceil(step / (std::numbers::pi / 2) - 1e-12));
  const double ox = scene.camera.position[0], oy = scene.camera.position[1];
  std::vector<SectorTruth> out(n);
  for (int i = 0; i < n; ++i) {
    const double start = scene.camera.yaw + i * step - step / 2;
    double best = kInf;
    for (int k = 0; k < pieces; ++k) {
      const Wedge w{start + k * step / pieces, step / pieces};
      best = std::min(best, nearest_in_wedge(scene, ox, oy, w, options));
    }
    if (best < options.max_range_m) {
      out[i] = {true, best};
    } else {
      out[i] = {false, options.max_range_m};
    }
  }
  return out;
}

}  // namespace panonav::scenegen
