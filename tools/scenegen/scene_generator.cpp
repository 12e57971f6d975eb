// SPDX-License-Identifier: Apache-2.0
#include "scene_generator.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "rng.hpp"

namespace panonav::scenegen {
namespace {

struct Rect {
  double x0, y0, x1, y1;
};

Material random_material(Rng& rng, std::array<float, 3> base, float spread, Texture texture,
                         double scale) {
  Material m;
  for (int c = 0; c < 3; ++c) {
    m.colour[c] =
        std::clamp(base[c] + static_cast<float>(rng.uniform(-spread, spread)), 0.02f, 1.0f);
  }
  m.texture = texture;
  m.scale = static_cast<float>(scale);
  return m;
}

Texture random_texture(Rng& rng) {
  return static_cast<Texture>(rng.integer(0, 4));
}

class Builder {
 public:
  Builder(Rng& rng, Scene& scene) : rng_(rng), s_(scene) {}

  void room() {
    const double w = rng_.uniform(3.0, 8.0);
    const double d = rng_.uniform(3.0, 8.0);
    s_.ceiling_height = rng_.uniform(2.4, 3.2);
    s_.l_shaped = rng_.chance(0.4);
    if (s_.l_shaped) {
      // The cut takes a corner away; what stays is at least 1.5 m wide in both wings.
      const double cw = rng_.uniform(0.3, 0.6) * (w - 1.5);
      const double cd = rng_.uniform(0.3, 0.6) * (d - 1.5);
      s_.outline = {{0, 0}, {w, 0}, {w, d - cd}, {w - cw, d - cd}, {w - cw, d}, {0, d}};
    } else {
      s_.outline = {{0, 0}, {w, 0}, {w, d}, {0, d}};
    }
    s_.floor_material = random_material(rng_, {0.45f, 0.35f, 0.25f}, 0.2f,
                                        rng_.chance(0.5) ? Texture::kTiles : Texture::kStripes,
                                        rng_.uniform(0.2, 0.6));
    s_.ceiling_material = random_material(rng_, {0.9f, 0.9f, 0.88f}, 0.08f, Texture::kNoise, 0.5);
    s_.wall_material = random_material(rng_, {0.75f, 0.72f, 0.65f}, 0.2f,
                                       rng_.chance(0.7) ? Texture::kNoise : Texture::kStripes,
                                       rng_.uniform(0.1, 0.5));
    s_.light = {rng_.uniform(0.3, 0.7) * w, rng_.uniform(0.3, 0.7) * d, s_.ceiling_height - 0.2};
    if (!inside_outline(s_.outline, s_.light[0], s_.light[1]))
      s_.light = {w * 0.25, d * 0.25, s_.light[2]};
  }

  void wall_patches() {
    const int n = static_cast<int>(s_.outline.size());
    for (int i = 0; i < n; ++i) {
      const Vec2 a = s_.outline[i];
      const Vec2 b = s_.outline[(i + 1) % n];
      const double len = std::hypot(b.x - a.x, b.y - a.y);
      double s = rng_.uniform(0.2, 0.8);
      while (true) {
        const int kind = rng_.integer(0, 3);  // 3: leave a gap
        const double width = kind == 0 ? rng_.uniform(0.8, 1.0) : rng_.uniform(0.6, 2.0);
        if (s + width > len - 0.2) break;
        WallPatch p;
        p.wall = i;
        p.s0 = s;
        p.s1 = s + width;
        if (kind == 0) {
          p.label = kDoor;
          p.z0 = 0.0;
          p.z1 = rng_.uniform(2.0, 2.2);
          p.material = random_material(rng_, {0.5f, 0.32f, 0.18f}, 0.2f, Texture::kStripes, 0.05);
        } else if (kind == 1) {
          p.label = kWindow;
          p.z0 = rng_.uniform(0.7, 1.1);
          p.z1 = std::min(s_.ceiling_height - 0.2, p.z0 + rng_.uniform(0.8, 1.4));
          p.material = random_material(rng_, {0.7f, 0.85f, 0.95f}, 0.1f, Texture::kPlain, 1.0);
        } else if (kind == 2) {
          p.label = kBoard;
          p.z0 = rng_.uniform(0.8, 1.1);
          p.z1 = p.z0 + rng_.uniform(0.7, 1.2);
          p.material = rng_.chance(0.5)
                           ? random_material(rng_, {0.92f, 0.92f, 0.92f}, 0.05f, Texture::kPlain, 1)
                           : random_material(rng_, {0.1f, 0.25f, 0.15f}, 0.08f, Texture::kNoise, 1);
        }
        if (kind != 3) s_.patches.push_back(p);
        s += width + rng_.uniform(0.3, 1.5);
      }
    }
  }

  void columns_and_beams() {
    const double h = s_.ceiling_height;
    const int columns = rng_.integer(0, 2);
    for (int i = 0; i < columns; ++i) {
      const double half = rng_.uniform(0.15, 0.3);
      Material m = random_material(rng_, {0.78f, 0.76f, 0.7f}, 0.15f, Texture::kNoise, 0.3);
      for (int attempt = 0; attempt < 20; ++attempt) {
        const Rect r = random_rect_against_wall_or_free(2 * half, 2 * half, 0.3);
        if (!fits(r)) continue;
        if (rng_.chance(0.3)) {
          s_.cylinders.push_back({(r.x0 + r.x1) / 2, (r.y0 + r.y1) / 2, half, 0.0, h, kColumn, m});
        } else {
          s_.boxes.push_back({{r.x0, r.y0, 0.0}, {r.x1, r.y1, h}, kColumn, m});
        }
        occupied_.push_back(r);
        break;
      }
    }
    const int beams = rng_.integer(0, 2);
    const Rect bb = bounds();
    for (int i = 0; i < beams; ++i) {
      const double width = rng_.uniform(0.2, 0.4);
      const double depth = rng_.uniform(0.2, 0.4);
      Material m = random_material(rng_, {0.8f, 0.78f, 0.74f}, 0.1f, Texture::kNoise, 0.3);
      const bool along_x = rng_.chance(0.5);
      // The beam runs wall to wall; in an L room it spans only the part of the bounds it is in,
      // found by probing the outline just inside both ends.
      if (along_x) {
        const double y = rng_.uniform(bb.y0 + 0.5, bb.y1 - 0.5 - width);
        double x1 = bb.x1;
        if (!inside_outline(s_.outline, bb.x1 - 0.01, y + width)) x1 = cut_x();
        s_.boxes.push_back({{bb.x0, y, h - depth}, {x1, y + width, h}, kBeam, m});
      } else {
        const double x = rng_.uniform(bb.x0 + 0.5, bb.x1 - 0.5 - width);
        double y1 = bb.y1;
        if (!inside_outline(s_.outline, x + width, bb.y1 - 0.01)) y1 = cut_y();
        s_.boxes.push_back({{x, bb.y0, h - depth}, {x + width, y1, h}, kBeam, m});
      }
    }
  }

  void furniture() {
    const int tables = rng_.integer(0, 2);
    for (int i = 0; i < tables; ++i) table();
    const int chairs = rng_.integer(0, 4);
    for (int i = 0; i < chairs; ++i) chair();
    if (rng_.chance(0.5)) sofa();
    const int bookcases = rng_.integer(0, 2);
    for (int i = 0; i < bookcases; ++i) bookcase();
    const int clutter = rng_.integer(1, 6);
    for (int i = 0; i < clutter; ++i) clutter_item();
  }

  void camera() {
    Camera& c = s_.camera;
    c.yaw = rng_.uniform(-std::numbers::pi, std::numbers::pi);
    c.pitch = rng_.uniform(-0.05, 0.05);
    c.roll = rng_.uniform(-0.05, 0.05);
    const double height = rng_.uniform(0.3, 1.2) + rng_.uniform(-0.02, 0.02);
    const Rect bb = bounds();
    for (int attempt = 0; attempt < 200; ++attempt) {
      const double x = rng_.uniform(bb.x0 + 0.5, bb.x1 - 0.5);
      const double y = rng_.uniform(bb.y0 + 0.5, bb.y1 - 0.5);
      const Rect r{x - 0.3, y - 0.3, x + 0.3, y + 0.3};
      if (fits(r)) {
        c.position = {x, y, height};
        return;
      }
    }
    // A crowded room: take furniture away until the robot fits (never reached in practice).
    s_.boxes.erase(
        std::remove_if(s_.boxes.begin(), s_.boxes.end(),
                       [](const Box& b) { return b.label != kColumn && b.label != kBeam; }),
        s_.boxes.end());
    s_.cylinders.clear();
    c.position = {bb.x0 + 0.5, bb.y0 + 0.5, height};
  }

 private:
  Rect bounds() const {
    Rect r{1e9, 1e9, -1e9, -1e9};
    for (const Vec2& v : s_.outline) {
      r.x0 = std::min(r.x0, v.x);
      r.y0 = std::min(r.y0, v.y);
      r.x1 = std::max(r.x1, v.x);
      r.y1 = std::max(r.y1, v.y);
    }
    return r;
  }
  double cut_x() const { return s_.outline[3].x; }  // the L's inner corner
  double cut_y() const { return s_.outline[3].y; }

  bool fits(const Rect& r) const {
    for (double x : {r.x0, r.x1}) {
      for (double y : {r.y0, r.y1}) {
        if (!inside_outline(s_.outline, x, y)) return false;
      }
    }
    // The L's inner corner can poke into a rectangle whose four corners are all inside.
    if (s_.l_shaped) {
      const Vec2 c = s_.outline[3];
      if (c.x > r.x0 && c.x < r.x1 && c.y > r.y0 && c.y < r.y1) return false;
    }
    for (const Rect& o : occupied_) {
      if (r.x0 < o.x1 && o.x0 < r.x1 && r.y0 < o.y1 && o.y0 < r.y1) return false;
    }
    return true;
  }

  // A w x d footprint (w along x before any swap) either free-standing or with its back to a
  // random wall, `gap` from it.
  Rect random_rect_against_wall_or_free(double w, double d, double p_wall) {
    if (rng_.chance(p_wall)) return rect_against_wall(w, d);
    const Rect bb = bounds();
    if (rng_.chance(0.5)) std::swap(w, d);
    const double x = rng_.uniform(bb.x0 + 0.05, std::max(bb.x0 + 0.06, bb.x1 - w - 0.05));
    const double y = rng_.uniform(bb.y0 + 0.05, std::max(bb.y0 + 0.06, bb.y1 - d - 0.05));
    return {x, y, x + w, y + d};
  }

  // w along the wall, d away from it.
  Rect rect_against_wall(double w, double d) {
    const int n = static_cast<int>(s_.outline.size());
    const int i = rng_.integer(0, n - 1);
    const Vec2 a = s_.outline[i];
    const Vec2 b = s_.outline[(i + 1) % n];
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    const double s = rng_.uniform(0.0, std::max(0.0, len - w));
    const double ux = (b.x - a.x) / len, uy = (b.y - a.y) / len;
    const double nx = -uy, ny = ux;  // inward for a counter-clockwise outline
    const double gap = 0.01;
    const double px = a.x + ux * s + nx * gap, py = a.y + uy * s + ny * gap;
    const double qx = px + ux * w + nx * d, qy = py + uy * w + ny * d;
    return {std::min(px, qx), std::min(py, qy), std::max(px, qx), std::max(py, qy)};
  }

  bool place(double w, double d, double p_wall, Rect& out) {
    for (int attempt = 0; attempt < 30; ++attempt) {
      const Rect r = random_rect_against_wall_or_free(w, d, p_wall);
      if (fits(r)) {
        occupied_.push_back(r);
        out = r;
        return true;
      }
    }
    return false;
  }

  void legs(const Rect& r, double height, double t, Label label, const Material& m) {
    for (double x : {r.x0, r.x1 - t}) {
      for (double y : {r.y0, r.y1 - t}) {
        s_.boxes.push_back({{x, y, 0.0}, {x + t, y + t, height}, label, m});
      }
    }
  }

  void table() {
    Rect r;
    if (!place(rng_.uniform(0.6, 1.8), rng_.uniform(0.6, 1.0), 0.2, r)) return;
    const double top = rng_.uniform(0.7, 0.78);
    Material m = random_material(rng_, {0.55f, 0.4f, 0.28f}, 0.25f, random_texture(rng_), 0.1);
    if (rng_.chance(0.25)) {
      // A round table: a disc on a central post.
      const double cx = (r.x0 + r.x1) / 2, cy = (r.y0 + r.y1) / 2;
      const double rad = std::min(r.x1 - r.x0, r.y1 - r.y0) / 2;
      s_.cylinders.push_back({cx, cy, rad, top - 0.04, top, kTable, m});
      s_.cylinders.push_back({cx, cy, 0.05, 0.0, top - 0.04, kTable, m});
    } else {
      s_.boxes.push_back({{r.x0, r.y0, top - 0.04}, {r.x1, r.y1, top}, kTable, m});
      legs(r, top - 0.04, 0.05, kTable, m);
    }
    if (rng_.chance(0.6)) {
      // Something on the table.
      const double cx = rng_.uniform(r.x0 + 0.15, r.x1 - 0.15);
      const double cy = rng_.uniform(r.y0 + 0.15, r.y1 - 0.15);
      const double h = rng_.uniform(0.05, 0.3);
      Material c = random_material(rng_, {0.5f, 0.5f, 0.5f}, 0.45f, random_texture(rng_), 0.05);
      s_.boxes.push_back({{cx - 0.1, cy - 0.08, top}, {cx + 0.1, cy + 0.08, top + h}, kClutter, c});
    }
  }

  void chair() {
    Rect r;
    const double size = rng_.uniform(0.4, 0.5);
    if (!place(size, size, 0.0, r)) return;
    Material m = random_material(rng_, {0.4f, 0.3f, 0.3f}, 0.3f, random_texture(rng_), 0.05);
    const double seat = rng_.uniform(0.42, 0.48);
    s_.boxes.push_back({{r.x0, r.y0, seat - 0.05}, {r.x1, r.y1, seat}, kChair, m});
    legs(r, seat - 0.05, 0.04, kChair, m);
    // The back stands on one of the four sides.
    const int side = rng_.integer(0, 3);
    Box back{{r.x0, r.y0, seat}, {r.x1, r.y1, seat + rng_.uniform(0.35, 0.5)}, kChair, m};
    if (side == 0) back.hi[0] = r.x0 + 0.05;
    if (side == 1) back.lo[0] = r.x1 - 0.05;
    if (side == 2) back.hi[1] = r.y0 + 0.05;
    if (side == 3) back.lo[1] = r.y1 - 0.05;
    s_.boxes.push_back(back);
  }

  void sofa() {
    const double w = rng_.uniform(1.2, 2.2), d = rng_.uniform(0.8, 0.95);
    Rect r;
    if (!place(w, d, 0.7, r)) return;
    Material m = random_material(rng_, {0.35f, 0.35f, 0.45f}, 0.3f, Texture::kNoise, 0.03);
    const double seat = rng_.uniform(0.4, 0.48), top = rng_.uniform(0.75, 0.9);
    s_.boxes.push_back({{r.x0, r.y0, 0.0}, {r.x1, r.y1, seat}, kSofa, m});
    // The back along the longer side nearest a wall is a detail the labels don't need: use the
    // longer side with the lower coordinate.
    Box back{{r.x0, r.y0, seat}, {r.x1, r.y1, top}, kSofa, m};
    if (r.x1 - r.x0 > r.y1 - r.y0) {
      back.hi[1] = r.y0 + 0.2;
    } else {
      back.hi[0] = r.x0 + 0.2;
    }
    s_.boxes.push_back(back);
  }

  void bookcase() {
    const double w = rng_.uniform(0.6, 1.4), d = rng_.uniform(0.28, 0.4);
    Rect r;
    if (!place(w, d, 1.0, r)) return;
    Material m = random_material(rng_, {0.45f, 0.3f, 0.2f}, 0.2f, Texture::kStripes, 0.35);
    const double h = std::min(s_.ceiling_height - 0.1, rng_.uniform(1.2, 2.2));
    s_.boxes.push_back({{r.x0, r.y0, 0.0}, {r.x1, r.y1, h}, kBookcase, m});
  }

  void clutter_item() {
    const double size = rng_.uniform(0.1, 0.5);
    Rect r;
    if (!place(size, size * rng_.uniform(0.6, 1.0), 0.3, r)) return;
    Material m = random_material(rng_, {0.5f, 0.5f, 0.5f}, 0.45f, random_texture(rng_), 0.05);
    const double h = rng_.uniform(0.08, 0.8);
    if (rng_.chance(0.4)) {
      const double rad = std::min(r.x1 - r.x0, r.y1 - r.y0) / 2;
      s_.cylinders.push_back({(r.x0 + r.x1) / 2, (r.y0 + r.y1) / 2, rad, 0.0, h, kClutter, m});
    } else {
      s_.boxes.push_back({{r.x0, r.y0, 0.0}, {r.x1, r.y1, h}, kClutter, m});
    }
  }

  Rng& rng_;
  Scene& s_;
  std::vector<Rect> occupied_;
};

}  // namespace

Scene generate_scene(std::uint64_t seed) {
  Scene scene;
  scene.seed = seed;
  Rng rng(seed ^ 0x5CE7E5CE7E5CE7Eull);
  Builder b(rng, scene);
  b.room();
  b.wall_patches();
  b.columns_and_beams();
  b.furniture();
  b.camera();
  return scene;
}

}  // namespace panonav::scenegen
