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

// A wedge's bounding rays, as unit vectors (computed once per sector piece).
struct Wedge {
  double c0, s0, c1, s1;
};

// The part of `p` in the wedge, which spans less than half a turn.
Poly<P2> clip_wedge(const Poly<P2>& p, const Wedge& w) {
  const Poly<P2> left = clip(
      p, [&](const P2& q) { return w.c0 * q.y - w.s0 * q.x; }, lerp2);
  return clip(
      left, [&](const P2& q) { return w.s1 * q.x - w.c1 * q.y; }, lerp2);
}

// A mesh's bounding box relative to the robot's axis, and the box's distance from that axis.
struct MeshBounds {
  double x0, y0, x1, y1, z0, z1, distance;
  const TriangleMesh* mesh = nullptr;
};

MeshBounds mesh_bounds(const TriangleMesh& m, double ox, double oy) {
  MeshBounds b{kInf, kInf, -kInf, -kInf, kInf, -kInf, 0.0};
  for (std::size_t i = 0; i + 2 < m.positions.size(); i += 3) {
    const double x = m.positions[i] - ox, y = m.positions[i + 1] - oy, z = m.positions[i + 2];
    b.x0 = std::min(b.x0, x);
    b.x1 = std::max(b.x1, x);
    b.y0 = std::min(b.y0, y);
    b.y1 = std::max(b.y1, y);
    b.z0 = std::min(b.z0, z);
    b.z1 = std::max(b.z1, z);
  }
  const double dx = std::max({b.x0, -b.x1, 0.0}), dy = std::max({b.y0, -b.y1, 0.0});
  b.distance = std::hypot(dx, dy);
  return b;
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
  std::vector<Wedge> wedges(static_cast<std::size_t>(n * pieces));
  for (int k = 0; k < n * pieces; ++k) {
    const double a0 = start + k * step / pieces, a1 = a0 + step / pieces;
    wedges[static_cast<std::size_t>(k)] = {std::cos(a0), std::sin(a0), std::cos(a1), std::sin(a1)};
  }
  const double lo = options.min_obstacle_height_m, hi = options.robot_height_m;
  std::vector<double> best(n, kInf);
  double farthest = kInf;  // the largest range found so far: nothing beyond it can matter
  // Nearest meshes first, each skipped whole when its bounding box lies behind what the
  // sectors it spans already have (most furniture, seen past other furniture or walls).
  std::vector<MeshBounds> order;
  for (const TriangleMesh& m : scene.meshes) {
    if (!m.obstacle || m.robot_body || m.positions.size() < 9) continue;
    MeshBounds b = mesh_bounds(m, ox, oy);
    if (b.z1 < lo || b.z0 > hi) continue;
    b.mesh = &m;
    order.push_back(b);
  }
  std::sort(order.begin(), order.end(),
            [](const MeshBounds& a, const MeshBounds& b) { return a.distance < b.distance; });
  for (const MeshBounds& bounds : order) {
    const TriangleMesh& m = *bounds.mesh;
    if (bounds.distance >= farthest) break;  // sorted: so is every mesh after it
    if (bounds.distance > 0.0) {
      // The box's corners give the azimuths it spans (under half a turn, as it misses the axis).
      const double cx[4] = {bounds.x0, bounds.x1, bounds.x1, bounds.x0};
      const double cy[4] = {bounds.y0, bounds.y0, bounds.y1, bounds.y1};
      const double ref = std::atan2(cy[0], cx[0]);
      double amin = 0.0, amax = 0.0;
      for (int k = 1; k < 4; ++k) {
        const double d = wrap(std::atan2(cy[k], cx[k]) - ref + std::numbers::pi) - std::numbers::pi;
        amin = std::min(amin, d);
        amax = std::max(amax, d);
      }
      const int first = static_cast<int>(std::floor(wrap(ref + amin - start) / step));
      const int count = static_cast<int>(std::floor((amax - amin) / step)) + 2;
      double worst = 0.0;
      for (int c = 0; c < count && c < n; ++c) {
        worst = std::max(worst, best[static_cast<std::size_t>((first + c) % n)]);
      }
      if (bounds.distance >= worst) continue;
    }
    for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
      Poly<P3> tri;
      bool valid = true, below = true, above = true;
      for (int k = 0; k < 3; ++k) {
        const std::size_t vi = m.indices[t + k];
        if (3 * vi + 2 >= m.positions.size()) {
          valid = false;
          break;
        }
        tri.v[k] = {m.positions[3 * vi] - ox, m.positions[3 * vi + 1] - oy,
                    m.positions[3 * vi + 2]};
        below &= tri.v[k].z < lo;
        above &= tri.v[k].z > hi;
      }
      if (!valid || below || above) continue;
      tri.n = 3;
      const Poly<P3> cut_low = clip(
          tri, [&](const P3& q) { return q.z - lo; }, lerp3);
      const Poly<P3> band = clip(
          cut_low, [&](const P3& q) { return hi - q.z; }, lerp3);
      if (band.n == 0) continue;
      Poly<P2> flat;
      flat.n = band.n;
      for (int k = 0; k < band.n; ++k) flat.v[k] = {band.v[k].x, band.v[k].y};
      // Every point of the triangle is at least this far: a triangle behind everything found so
      // far in all sectors changes nothing (the usual case for furniture seen past furniture).
      const double nearest = polygon_distance(flat);
      if (nearest >= farthest) continue;
      if (nearest == 0.0) {
        for (double& b : best) b = 0.0;  // the robot stands inside the obstacle
        farthest = 0.0;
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
      bool changed = false;
      for (int c = 0; c < count && c < n; ++c) {
        const int i = (first + c) % n;
        if (nearest >= best[static_cast<std::size_t>(i)]) continue;
        for (int k = 0; k < pieces; ++k) {
          const Poly<P2> part = clip_wedge(flat, wedges[static_cast<std::size_t>(i * pieces + k)]);
          const double d = polygon_distance(part);
          if (d < best[static_cast<std::size_t>(i)]) {
            best[static_cast<std::size_t>(i)] = d;
            changed = true;
          }
        }
      }
      if (changed) farthest = *std::max_element(best.begin(), best.end());
    }
  }
  std::vector<SectorTruth> out(n);
  for (int i = 0; i < n; ++i) {
    const double b = best[static_cast<std::size_t>(i)];
    out[static_cast<std::size_t>(i)] =
        b < options.max_range_m ? SectorTruth{true, b} : SectorTruth{false, options.max_range_m};
  }
  return out;
}

}  // namespace panonav::scenegen
