// SPDX-License-Identifier: Apache-2.0
// Generated scenes: valid by construction, varied across seeds, and their rendered points agree
// with the exact sectors.
#include "scene_generator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

#include "ray_caster.hpp"
#include "sector_truth.hpp"

namespace panonav::scenegen {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(SceneGenerator, CameraInsideTheRoomAtRobotHeightWithSmallTilt) {
  int l_rooms = 0;
  std::set<Label> labels;
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    const Scene s = generate_scene(seed);
    EXPECT_EQ(s.seed, seed);
    const Camera& c = s.camera;
    EXPECT_TRUE(inside_outline(s.outline, c.position[0], c.position[1])) << seed;
    EXPECT_GE(c.position[2], 0.27) << seed;
    EXPECT_LE(c.position[2], 1.23) << seed;
    EXPECT_LE(std::abs(c.pitch), 0.05);
    EXPECT_LE(std::abs(c.roll), 0.05);
    EXPECT_TRUE(s.outline.size() == 4 || s.outline.size() == 6);
    l_rooms += s.l_shaped ? 1 : 0;
    for (const Box& b : s.boxes) {
      labels.insert(b.label);
      for (int k = 0; k < 3; ++k) EXPECT_LT(b.lo[k], b.hi[k]) << seed;
    }
    for (const Cylinder& cy : s.cylinders) labels.insert(cy.label);
    for (const WallPatch& p : s.patches) labels.insert(p.label);
  }
  EXPECT_GT(l_rooms, 5);
  EXPECT_LT(l_rooms, 35);
  // Every object class of the spec turns up somewhere in 40 scenes.
  for (Label l :
       {kBeam, kBoard, kBookcase, kChair, kClutter, kColumn, kDoor, kSofa, kTable, kWindow}) {
    EXPECT_TRUE(labels.count(l)) << static_cast<int>(l);
  }
}

TEST(SceneGenerator, PatchesFitTheirWallsAndObjectsTheRoom) {
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    const Scene s = generate_scene(seed);
    const int n = static_cast<int>(s.outline.size());
    for (const WallPatch& p : s.patches) {
      ASSERT_GE(p.wall, 0);
      ASSERT_LT(p.wall, n);
      const Vec2 a = s.outline[p.wall], b = s.outline[(p.wall + 1) % n];
      EXPECT_GE(p.s0, 0.0);
      EXPECT_LT(p.s0, p.s1);
      EXPECT_LE(p.s1, std::hypot(b.x - a.x, b.y - a.y)) << seed;
      EXPECT_GE(p.z0, 0.0);
      EXPECT_LT(p.z0, p.z1);
      EXPECT_LE(p.z1, s.ceiling_height) << seed;
      for (const WallPatch& q : s.patches) {
        if (&q == &p || q.wall != p.wall) continue;
        EXPECT_TRUE(p.s1 <= q.s0 || q.s1 <= p.s0) << seed << " wall " << p.wall;
      }
    }
    // Beams run wall to wall, so their ends touch the outline; everything else stands inside.
    for (const Box& b : s.boxes) {
      if (b.label == kBeam) continue;
      for (double x : {b.lo[0], b.hi[0]}) {
        for (double y : {b.lo[1], b.hi[1]}) {
          EXPECT_TRUE(inside_outline(s.outline, x, y)) << seed << " label " << int(b.label);
        }
      }
      EXPECT_LE(b.hi[2], s.ceiling_height + 1e-12);
    }
    for (const Cylinder& c : s.cylinders) {
      EXPECT_TRUE(inside_outline(s.outline, c.cx, c.cy)) << seed;
      EXPECT_LE(c.z1, s.ceiling_height + 1e-12);
    }
  }
}

TEST(SceneGenerator, EveryPixelHitsSomethingInAClosedRoom) {
  for (std::uint64_t seed = 100; seed < 105; ++seed) {
    const Panorama p = render(generate_scene(seed), 128, 64);
    for (std::size_t i = 0; i < p.depth.size(); ++i) {
      ASSERT_TRUE(std::isfinite(p.depth[i]) && p.depth[i] > 0.0f) << seed << " pixel " << i;
      ASSERT_GE(p.labels[i], 1);
      ASSERT_LE(p.labels[i], 13);
    }
  }
}

// Every rendered obstacle point lies no nearer than its sector's exact range, and in each
// obstacle sector some rendered point comes close to it: the sectors and the images describe the
// same geometry. The camera rotation is written out again here rather than taken from the caster.
TEST(SceneGenerator, RenderedObstaclePointsAgreeWithExactSectors) {
  const SectorTruthOptions o;
  const int w = 512, h = 256;
  for (std::uint64_t seed = 7; seed < 10; ++seed) {
    const Scene s = generate_scene(seed);
    const Panorama p = render(s, w, h);
    const auto truth = exact_sectors(s, o);
    const Camera& c = s.camera;
    std::vector<double> seen(o.sectors, 1e9);
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < w; ++u) {
        const std::size_t i = static_cast<std::size_t>(v) * w + u;
        const int label = p.labels[i];
        if (label == kFloor || label == kCeiling) continue;
        const double az = kPi * (1.0 - 2.0 * (u + 0.5) / w);
        const double el = kPi / 2 - kPi * (v + 0.5) / h;
        double x = std::cos(el) * std::cos(az), y = std::cos(el) * std::sin(az), z = std::sin(el);
        // Rx(roll), then Ry(pitch), then Rz(yaw).
        double t = y * std::cos(c.roll) - z * std::sin(c.roll);
        z = y * std::sin(c.roll) + z * std::cos(c.roll);
        y = t;
        t = x * std::cos(c.pitch) + z * std::sin(c.pitch);
        z = -x * std::sin(c.pitch) + z * std::cos(c.pitch);
        x = t;
        t = x * std::cos(c.yaw) - y * std::sin(c.yaw);
        y = x * std::sin(c.yaw) + y * std::cos(c.yaw);
        x = t;
        const double d = p.depth[i];
        const double height = c.position[2] + d * z;
        if (height < o.min_obstacle_height_m || height > o.robot_height_m) continue;
        const double range = std::hypot(d * x, d * y);
        double rel = std::atan2(y, x) - c.yaw + kPi / o.sectors;
        rel -= 2 * kPi * std::floor(rel / (2 * kPi));
        const int sector = std::min(o.sectors - 1, static_cast<int>(rel / (2 * kPi / o.sectors)));
        // float depth: a few micrometres of rounding.
        EXPECT_GE(range, truth[sector].range_m - 1e-4) << seed << " sector " << sector;
        seen[sector] = std::min(seen[sector], range);
      }
    }
    for (int k = 0; k < o.sectors; ++k) {
      if (!truth[k].obstacle) continue;
      // Pixels are 0.7 degrees apart, so an object that enters a sector by a sliver may have no
      // pixel there: its pixels then lie in the neighbouring sector, at about the same range.
      const double near =
          std::min({seen[k], seen[(k + 1) % o.sectors], seen[(k + o.sectors - 1) % o.sectors]});
      EXPECT_LT(near, truth[k].range_m * 1.1 + 0.05) << seed << " sector " << k;
    }
  }
}

}  // namespace
}  // namespace panonav::scenegen
