// SPDX-License-Identifier: Apache-2.0
#include "ray_caster.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>

namespace panonav::scenegen {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kEps = 1e-9;

struct Hit {
  double t = kInf;
  Label label = kUnknown;
  const Material* material = nullptr;
  double normal[3] = {0, 0, 1};
};

void hit_room(const Scene& s, const double o[3], const double d[3], Hit& h) {
  if (d[2] < -kEps) {
    const double t = -o[2] / d[2];
    if (t < h.t) h = {t, kFloor, &s.floor_material, {0, 0, 1}};
  } else if (d[2] > kEps) {
    const double t = (s.ceiling_height - o[2]) / d[2];
    if (t < h.t) h = {t, kCeiling, &s.ceiling_material, {0, 0, -1}};
  }
  const int n = static_cast<int>(s.outline.size());
  int wall = -1;
  for (int i = 0; i < n; ++i) {
    const Vec2& a = s.outline[i];
    const Vec2& b = s.outline[(i + 1) % n];
    // Walls are axis-aligned: a segment is either at constant x or at constant y.
    if (a.x == b.x) {
      if (std::abs(d[0]) < kEps) continue;
      const double t = (a.x - o[0]) / d[0];
      if (t <= 0.0 || t >= h.t) continue;
      const double y = o[1] + t * d[1];
      if (y < std::min(a.y, b.y) || y > std::max(a.y, b.y)) continue;
      h.t = t;
    } else {
      if (std::abs(d[1]) < kEps) continue;
      const double t = (a.y - o[1]) / d[1];
      if (t <= 0.0 || t >= h.t) continue;
      const double x = o[0] + t * d[0];
      if (x < std::min(a.x, b.x) || x > std::max(a.x, b.x)) continue;
      h.t = t;
    }
    wall = i;
  }
  if (wall < 0) return;
  const Vec2& a = s.outline[wall];
  const Vec2& b = s.outline[(wall + 1) % n];
  const double len = std::hypot(b.x - a.x, b.y - a.y);
  const double ux = (b.x - a.x) / len, uy = (b.y - a.y) / len;
  h.label = kWall;
  h.material = &s.wall_material;
  h.normal[0] = -uy;  // inward for a counter-clockwise outline
  h.normal[1] = ux;
  h.normal[2] = 0.0;
  const double px = o[0] + h.t * d[0] - a.x, py = o[1] + h.t * d[1] - a.y;
  const double along = px * ux + py * uy;
  const double z = o[2] + h.t * d[2];
  for (const WallPatch& p : s.patches) {
    if (p.wall == wall && along >= p.s0 && along < p.s1 && z >= p.z0 && z < p.z1) {
      h.label = p.label;
      h.material = &p.material;
      break;
    }
  }
}

void hit_box(const Box& box, const double o[3], const double d[3], const double inv_d[3], Hit& h) {
  double t0 = -kInf, t1 = kInf;
  int axis = -1;
  double sign = 0.0;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < kEps) {
      if (o[k] < box.lo[k] || o[k] > box.hi[k]) return;
      continue;
    }
    double a = (box.lo[k] - o[k]) * inv_d[k], b = (box.hi[k] - o[k]) * inv_d[k];
    double face = -1.0;  // entering through the low face: its normal points down the axis
    if (a > b) {
      std::swap(a, b);
      face = 1.0;
    }
    if (a > t0) {
      t0 = a;
      axis = k;
      sign = face;
    }
    t1 = std::min(t1, b);
    if (t0 > t1) return;
  }
  if (axis < 0 || t0 <= 0.0 || t0 >= h.t) return;
  h.t = t0;
  h.label = box.label;
  h.material = &box.material;
  h.normal[0] = h.normal[1] = h.normal[2] = 0.0;
  h.normal[axis] = sign;
}

void hit_cylinder(const Cylinder& c, const double o[3], const double d[3], Hit& h) {
  const double ox = o[0] - c.cx, oy = o[1] - c.cy;
  const double a = d[0] * d[0] + d[1] * d[1];
  if (a > kEps) {
    const double b = ox * d[0] + oy * d[1];
    const double cc = ox * ox + oy * oy - c.radius * c.radius;
    const double disc = b * b - a * cc;
    if (disc >= 0.0) {
      const double t = (-b - std::sqrt(disc)) / a;
      const double z = o[2] + t * d[2];
      if (t > 0.0 && t < h.t && z >= c.z0 && z <= c.z1) {
        h.t = t;
        h.label = c.label;
        h.material = &c.material;
        h.normal[0] = (ox + t * d[0]) / c.radius;
        h.normal[1] = (oy + t * d[1]) / c.radius;
        h.normal[2] = 0.0;
      }
    }
  }
  if (std::abs(d[2]) < kEps) return;
  // The cap facing the camera.
  const double zc = o[2] > c.z1 ? c.z1 : (o[2] < c.z0 ? c.z0 : kInf);
  if (zc == kInf) return;
  const double t = (zc - o[2]) / d[2];
  if (t <= 0.0 || t >= h.t) return;
  const double x = ox + t * d[0], y = oy + t * d[1];
  if (x * x + y * y > c.radius * c.radius) return;
  h.t = t;
  h.label = c.label;
  h.material = &c.material;
  h.normal[0] = h.normal[1] = 0.0;
  h.normal[2] = zc == c.z1 ? 1.0 : -1.0;
}

Hit first_hit(const Scene& s, const double o[3], const double d[3]) {
  Hit h;
  hit_room(s, o, d, h);
  // One division per axis per ray instead of per box: boxes are most of the primitives.
  const double inv_d[3] = {1.0 / d[0], 1.0 / d[1], 1.0 / d[2]};
  for (const Box& b : s.boxes) hit_box(b, o, d, inv_d, h);
  for (const Cylinder& c : s.cylinders) hit_cylinder(c, o, d, h);
  return h;
}

// Integer lattice hash, so textures are the same on every platform.
double cell_hash(double x, double y, double z) {
  auto ix = static_cast<std::uint32_t>(static_cast<std::int64_t>(std::floor(x)));
  auto iy = static_cast<std::uint32_t>(static_cast<std::int64_t>(std::floor(y)));
  auto iz = static_cast<std::uint32_t>(static_cast<std::int64_t>(std::floor(z)));
  std::uint32_t v = ix * 0x8DA6B343u ^ iy * 0xD8163841u ^ iz * 0xCB1AB31Fu;
  v ^= v >> 15;
  v *= 0x2C1B3C6Du;
  v ^= v >> 12;
  return static_cast<double>(v & 0xFFFFu) / 65535.0;
}

double texture_factor(const Material& m, const double p[3], const double n[3]) {
  const double s = m.scale;
  // Surface coordinates: the two axes the surface spans.
  const bool horizontal = std::abs(n[2]) > 0.5;
  const double u = horizontal ? p[0] : (std::abs(n[0]) > 0.5 ? p[1] : p[0]);
  const double v = horizontal ? p[1] : p[2];
  switch (m.texture) {
    case Texture::kPlain:
      return 1.0;
    case Texture::kNoise:
      return 0.88 + 0.12 * cell_hash(p[0] / s, p[1] / s, p[2] / s);
    case Texture::kStripes:
      return (static_cast<std::int64_t>(std::floor((horizontal ? u : v) / s)) & 1) ? 0.82 : 1.0;
    case Texture::kChecker:
      return ((static_cast<std::int64_t>(std::floor(u / s)) +
               static_cast<std::int64_t>(std::floor(v / s))) &
              1)
                 ? 0.7
                 : 1.0;
    case Texture::kTiles: {
      const double fu = u / s - std::floor(u / s), fv = v / s - std::floor(v / s);
      if (fu < 0.04 || fv < 0.04) return 0.6;
      return 0.9 + 0.1 * cell_hash(u / s, v / s, 0.0);
    }
  }
  return 1.0;
}

// Linear [0, 1] to 8 bits with gamma ~2, by table, which saves three square roots per pixel.
class GammaTable {
 public:
  static constexpr int kSteps = 4096;
  GammaTable() {
    for (int i = 0; i <= kSteps; ++i) {
      table_[i] = static_cast<std::uint8_t>(std::lround(std::sqrt(double(i) / kSteps) * 255.0));
    }
  }
  std::uint8_t operator()(double linear) const {
    const double x = std::clamp(linear, 0.0, 1.0) * kSteps;
    return table_[static_cast<int>(x + 0.5)];
  }

 private:
  std::uint8_t table_[kSteps + 1];
};

void shade(const Scene& s, const Hit& h, const double o[3], const double d[3], std::uint8_t* rgb) {
  if (h.material == nullptr) {
    rgb[0] = rgb[1] = rgb[2] = 0;
    return;
  }
  const double p[3] = {o[0] + h.t * d[0], o[1] + h.t * d[1], o[2] + h.t * d[2]};
  double l[3] = {s.light[0] - p[0], s.light[1] - p[1], s.light[2] - p[2]};
  const double dist2 = l[0] * l[0] + l[1] * l[1] + l[2] * l[2];
  const double inv = 1.0 / std::sqrt(dist2 + 1e-12);
  const double lambert =
      std::max(0.0, (l[0] * h.normal[0] + l[1] * h.normal[1] + l[2] * h.normal[2]) * inv);
  // No shadows: a soft ambient term keeps surfaces facing away from the light readable.
  const double light = 0.35 + 0.9 * lambert / (1.0 + 0.08 * dist2);
  const double f = light * texture_factor(*h.material, p, h.normal);
  static const GammaTable gamma;
  for (int c = 0; c < 3; ++c) rgb[c] = gamma(h.material->colour[c] * f);
}

void rotation(const Camera& c, double r[3][3]) {
  const double cy = std::cos(c.yaw), sy = std::sin(c.yaw);
  const double cp = std::cos(c.pitch), sp = std::sin(c.pitch);
  const double cr = std::cos(c.roll), sr = std::sin(c.roll);
  // Rz(yaw) * Ry(pitch) * Rx(roll).
  r[0][0] = cy * cp;
  r[0][1] = cy * sp * sr - sy * cr;
  r[0][2] = cy * sp * cr + sy * sr;
  r[1][0] = sy * cp;
  r[1][1] = sy * sp * sr + cy * cr;
  r[1][2] = sy * sp * cr - cy * sr;
  r[2][0] = -sp;
  r[2][1] = cp * sr;
  r[2][2] = cp * cr;
}

}  // namespace

RayHit cast_ray(const Scene& scene, const double origin[3], const double dir[3]) {
  const Hit h = first_hit(scene, origin, dir);
  return {h.t, h.label};
}

Panorama render(const Scene& scene, int width, int height) {
  Panorama out;
  out.width = width;
  out.height = height;
  const auto n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  out.rgb.resize(n * 3);
  out.depth.resize(n);
  out.labels.resize(n);
  double r[3][3];
  rotation(scene.camera, r);
  std::vector<double> cos_az(width), sin_az(width);
  for (int u = 0; u < width; ++u) {
    const double az = std::numbers::pi * (1.0 - 2.0 * (u + 0.5) / width);
    cos_az[u] = std::cos(az);
    sin_az[u] = std::sin(az);
  }
  const double* o = scene.camera.position.data();
  for (int v = 0; v < height; ++v) {
    const double el = std::numbers::pi / 2 - std::numbers::pi * (v + 0.5) / height;
    const double ce = std::cos(el), se = std::sin(el);
    for (int u = 0; u < width; ++u) {
      const double c[3] = {ce * cos_az[u], ce * sin_az[u], se};
      const double d[3] = {r[0][0] * c[0] + r[0][1] * c[1] + r[0][2] * c[2],
                           r[1][0] * c[0] + r[1][1] * c[1] + r[1][2] * c[2],
                           r[2][0] * c[0] + r[2][1] * c[1] + r[2][2] * c[2]};
      const Hit h = first_hit(scene, o, d);
      const std::size_t i = static_cast<std::size_t>(v) * width + u;
      out.depth[i] = static_cast<float>(h.t);
      out.labels[i] = h.label;
      shade(scene, h, o, d, &out.rgb[i * 3]);
    }
  }
  return out;
}

}  // namespace panonav::scenegen
