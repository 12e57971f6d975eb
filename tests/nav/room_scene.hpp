// SPDX-License-Identifier: Apache-2.0
// Analytic scenes for the free-space tests: an axis-aligned rectangular room (floor z = 0,
// ceiling, four walls) with optional boxes, ray-cast exactly from a camera with a known pose to
// make the depth (Euclidean range) and label maps a perfect network would output. The camera
// model is written here from the documented equirectangular convention, not taken from nav.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <vector>

#include "vision/image.hpp"

namespace panonav::testing {

inline constexpr std::uint8_t kFloor = 9, kCeiling = 4, kWall = 12, kChair = 5;

struct Box {
  double lo[3], hi[3];
  std::uint8_t label = kChair;
  bool body = false;  // part of the robot: its pixels are marked in Maps::body
};

struct Room {
  // Walls at x = -back, x = front, y = -right, y = left; ceiling at z = ceiling.
  double front = 3, back = 3, left = 3, right = 3, ceiling = 2.5;
  std::vector<Box> boxes;
  bool walls = true;  // false: an endless floor under a ceiling-less sky (no depth above)
};

struct Pose {
  double x = 0, y = 0, z = 0.5, roll = 0, pitch = 0, yaw = 0;
};

struct Maps {
  int width = 0, height = 0;
  std::vector<float> depth;
  std::vector<std::uint8_t> labels;
  std::vector<std::uint8_t> body;  // 255 where a body box is the nearest hit: the exact self mask
  vision::GrayView body_view() const {
    return {body.data(), width, height, static_cast<std::size_t>(width)};
  }
  // Every depth times f: a model whose scale is off by f.
  Maps scaled(float f) const {
    Maps m = *this;
    for (float& d : m.depth) d *= f;
    return m;
  }
  vision::DepthView depth_view() const {
    return {depth.data(), width, height, static_cast<std::size_t>(width)};
  }
  vision::LabelView label_view() const {
    return {labels.data(), width, height, static_cast<std::size_t>(width)};
  }
};

// Camera ray of pixel (u, v): centre column looks along +x, azimuth grows leftwards, row 0 up.
inline void camera_ray(int u, int v, int w, int h, double d[3]) {
  const double pi = std::numbers::pi;
  const double az = pi - 2 * pi * (u + 0.5) / w;
  const double el = pi / 2 - pi * (v + 0.5) / h;
  d[0] = std::cos(el) * std::cos(az);
  d[1] = std::cos(el) * std::sin(az);
  d[2] = std::sin(el);
}

// Rz(yaw) * Ry(pitch) * Rx(roll) applied to d, written out step by step.
inline void rotate(const Pose& p, double d[3]) {
  const double y1 = std::cos(p.roll) * d[1] - std::sin(p.roll) * d[2];
  const double z1 = std::sin(p.roll) * d[1] + std::cos(p.roll) * d[2];
  const double x1 = d[0];
  const double x2 = std::cos(p.pitch) * x1 + std::sin(p.pitch) * z1;
  const double z2 = -std::sin(p.pitch) * x1 + std::cos(p.pitch) * z1;
  d[0] = std::cos(p.yaw) * x2 - std::sin(p.yaw) * y1;
  d[1] = std::sin(p.yaw) * x2 + std::cos(p.yaw) * y1;
  d[2] = z2;
}

// Distance along d from o to the box, or +inf.
inline double hit_box(const Box& b, const double o[3], const double d[3]) {
  double t0 = 0, t1 = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    if (std::fabs(d[i]) < 1e-12) {
      if (o[i] < b.lo[i] || o[i] > b.hi[i]) return std::numeric_limits<double>::infinity();
      continue;
    }
    double a = (b.lo[i] - o[i]) / d[i], c = (b.hi[i] - o[i]) / d[i];
    if (a > c) std::swap(a, c);
    t0 = std::max(t0, a);
    t1 = std::min(t1, c);
  }
  return t0 <= t1 && t0 > 0 ? t0 : std::numeric_limits<double>::infinity();
}

inline Maps render(const Room& room, const Pose& pose, int w, int h) {
  Maps m;
  m.width = w;
  m.height = h;
  m.depth.resize(static_cast<std::size_t>(w) * h);
  m.labels.resize(m.depth.size());
  m.body.assign(m.depth.size(), 0);
  const double inf = std::numeric_limits<double>::infinity();
  const double o[3] = {pose.x, pose.y, pose.z};
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      double d[3];
      camera_ray(u, v, w, h, d);
      rotate(pose, d);
      double best = inf;
      std::uint8_t label = 0;
      bool body = false;
      auto consider = [&](double t, std::uint8_t l, bool b = false) {
        if (t > 0 && t < best) {
          best = t;
          label = l;
          body = b;
        }
      };
      if (d[2] < 0) consider(-o[2] / d[2], kFloor);
      if (room.walls) {
        if (d[2] > 0) consider((room.ceiling - o[2]) / d[2], kCeiling);
        if (d[0] > 0) consider((room.front - o[0]) / d[0], kWall);
        if (d[0] < 0) consider((-room.back - o[0]) / d[0], kWall);
        if (d[1] > 0) consider((room.left - o[1]) / d[1], kWall);
        if (d[1] < 0) consider((-room.right - o[1]) / d[1], kWall);
      }
      for (const Box& b : room.boxes) consider(hit_box(b, o, d), b.label, b.body);
      const std::size_t p = static_cast<std::size_t>(v) * w + u;
      m.depth[p] = best == inf ? std::numeric_limits<float>::quiet_NaN() : static_cast<float>(best);
      m.labels[p] = label;
      m.body[p] = body ? 255 : 0;
    }
  }
  return m;
}

}  // namespace panonav::testing
