// SPDX-License-Identifier: Apache-2.0
#include "mesh_sector_truth.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace panonav::scenegen {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTwoPi = 2.0 * std::numbers::pi;

struct P3 {
  double x, y, z;
};
struct P2 {
  double x, y;
};

// A triangle cut by one plane stays a convex polygon of at most 5 corners; two cuts, 5; fixed
// capacity keeps the per-triangle work free of allocation.
template <typename P>
struct Poly {
  P v[8];
  int n = 0;
};

// Keeps the part of `in` where side(p) >= 0 (Sutherland-Hodgman against one plane or line).
template <typename P, typename Side, typename Lerp>
Poly<P> clip(const Poly<P>& in, Side side, Lerp lerp) {
  Poly<P> out;
  for (int i = 0; i < in.n; ++i) {
    const P& a = in.v[i];
    const P& b = in.v[(i + 1) % in.n];
    const double sa = side(a), sb = side(b);
    if (sa >= 0.0 && out.n < 8) out.v[out.n++] = a;
    if ((sa >= 0.0) != (sb >= 0.0) && out.n < 8) out.v[out.n++] = lerp(a, b, sa / (sa - sb));
  }
  return out;
}

P3 lerp3(const P3& a, const P3& b, double t) {
  return {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), a.z + t * (b.z - a.z)};
}
P2 lerp2(const P2& a, const P2& b, double t) {
  return {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)};
}

double segment_distance(const P2& p, const P2& q) {
  const double sx = q.x - p.x, sy = q.y - p.y;
  const double len2 = sx * sx + sy * sy;
  const double k = len2 > 0.0 ? std::clamp(-(p.x * sx + p.y * sy) / len2, 0.0, 1.0) : 0.0;
  return std::hypot(p.x + k * sx, p.y + k * sy);
}

// Distance from the origin to a convex polygon (0 when the origin is inside it).
double polygon_distance(const Poly<P2>& p) {
  if (p.n == 0) return kInf;
  if (p.n == 1) return std::hypot(p.v[0].x, p.v[0].y);
  bool pos = false, neg = false;
  double best = kInf;
  for (int i = 0; i < p.n; ++i) {
    const P2& a = p.v[i];
    const P2& b = p.v[(i + 1) % p.n];
    const double cross = a.x * b.y - a.y * b.x;  // origin's side of edge ab
    pos |= cross > 0.0;
    neg |= cross < 0.0;
    best = std::min(best, segment_distance(a, b));
  }
  // Inside when the origin is on one side of every edge of a polygon with area.
  return (pos != neg && p.n >= 3) ? 0.0 : best;
}

// The part of `p` in the wedge of azimuths [a0, a0 + width], width < pi.
Poly<P2> clip_wedge(const Poly<P2>& p, double a0, double width) {
  const double c0 = std::cos(a0), s0 = std::sin(a0);
  const double c1 = std::cos(a0 + width), s1 = std::sin(a0 + width);
  const Poly<P2> left = clip(
      p, [&](const P2& q) { return c0 * q.y - s0 * q.x; }, lerp2);
  return clip(
      left, [&](const P2& q) { return s1 * q.x - c1 * q.y; }, lerp2);
}

// Wraps an angle into [0, 2 pi).
double wrap(double a) {
  return a - kTwoPi * std::floor(a / kTwoPi);
}

}  // namespace

std::vector<SectorTruth> exact_mesh_sectors(const TriangleScene& scene,
                                            const SectorTruthOptions& options) {
  const int n = std::max(1, options.sectors);
  const double step = kTwoPi / n;
  // Sectors wider than a quarter turn are cut in pieces so that each wedge is convex.
  const int pieces = static_cast<int>(std::ceil(step / (std::numbers::pi / 2) - 1e-12));
  const double ox = scene.camera.position[0], oy = scene.camera.position[1];
  // Sector 0 is centred on the robot's forward direction; its wedge starts half a step before.
  const double start = scene.camera.yaw - step / 2;
  std::vector<double> best(n, kInf);
  for (const TriangleMesh& m : scene.meshes) {
    if (!m.obstacle || m.robot_body) continue;
    for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
      Poly<P3> tri;
      bool valid = true;
      for (int k = 0; k < 3; ++k) {
        const std::size_t vi = m.indices[t + k];
        if (3 * vi + 2 >= m.positions.size()) {
          valid = false;
          break;
        }
        tri.v[k] = {m.positions[3 * vi] - ox, m.positions[3 * vi + 1] - oy,
                    m.positions[3 * vi + 2]};
      }
      if (!valid) continue;
      tri.n = 3;
      const double lo = options.min_obstacle_height_m, hi = options.robot_height_m;
      const Poly<P3> above = clip(
          tri, [&](const P3& q) { return q.z - lo; }, lerp3);
      const Poly<P3> band = clip(
          above, [&](const P3& q) { return hi - q.z; }, lerp3);
      if (band.n == 0) continue;
      Poly<P2> flat;
      flat.n = band.n;
      for (int k = 0; k < band.n; ++k) flat.v[k] = {band.v[k].x, band.v[k].y};
      if (polygon_distance(flat) == 0.0) {
        for (double& b : best) b = 0.0;  // the robot stands inside the obstacle
        continue;
      }
      // A convex polygon off the origin spans less than half a turn: the sectors it can touch
      // lie between its extreme azimuths, measured from the first corner.
      const double ref = std::atan2(flat.v[0].y, flat.v[0].x);
      double amin = 0.0, amax = 0.0;
      for (int k = 1; k < flat.n; ++k) {
        double d = std::atan2(flat.v[k].y, flat.v[k].x) - ref;
        d = wrap(d + std::numbers::pi) - std::numbers::pi;
        amin = std::min(amin, d);
        amax = std::max(amax, d);
      }
      const int first = static_cast<int>(std::floor(wrap(ref + amin - start) / step));
      const int count = static_cast<int>(std::floor((amax - amin) / step)) + 2;
      for (int c = 0; c < count && c < n; ++c) {
        const int i = (first + c) % n;
        for (int k = 0; k < pieces; ++k) {
          const double a0 = start + i * step + k * step / pieces;
          const Poly<P2> part = clip_wedge(flat, a0, step / pieces);
          best[i] = std::min(best[i], polygon_distance(part));
        }
      }
    }
  }
  std::vector<SectorTruth> out(n);
  for (int i = 0; i < n; ++i) {
    out[i] = best[i] < options.max_range_m ? SectorTruth{true, best[i]}
                                           : SectorTruth{false, options.max_range_m};
  }
  return out;
}

}  // namespace panonav::scenegen
