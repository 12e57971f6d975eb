// SPDX-License-Identifier: Apache-2.0
// Depths and labels against a room whose geometry is known by hand.
#include "ray_caster.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "scene.hpp"

namespace panonav::scenegen {
namespace {

constexpr double kPi = std::numbers::pi;

// 6 m along x, 4 m along y, 2.5 m high; camera 0.8 m above the centre.
Scene centred_room() {
  Camera cam;
  cam.position = {3.0, 2.0, 0.8};
  return empty_room(6.0, 4.0, 2.5, cam);
}

TEST(RayCaster, AxisRaysHitTheWallsAtTheirDistance) {
  const Scene s = centred_room();
  const double* o = s.camera.position.data();
  const double east[3] = {1, 0, 0}, north[3] = {0, 1, 0}, west[3] = {-1, 0, 0};
  const double down[3] = {0, 0, -1}, up[3] = {0, 0, 1};
  EXPECT_NEAR(cast_ray(s, o, east).t, 3.0, 1e-12);
  EXPECT_EQ(cast_ray(s, o, east).label, kWall);
  EXPECT_NEAR(cast_ray(s, o, north).t, 2.0, 1e-12);
  EXPECT_NEAR(cast_ray(s, o, west).t, 3.0, 1e-12);
  EXPECT_NEAR(cast_ray(s, o, down).t, 0.8, 1e-12);
  EXPECT_EQ(cast_ray(s, o, down).label, kFloor);
  EXPECT_NEAR(cast_ray(s, o, up).t, 1.7, 1e-12);
  EXPECT_EQ(cast_ray(s, o, up).label, kCeiling);
}

TEST(RayCaster, PanoramaPixelsFollowTheEquirectangularConvention) {
  const Scene s = centred_room();
  const int w = 512, h = 256;
  const Panorama p = render(s, w, h);
  ASSERT_EQ(p.depth.size(), static_cast<std::size_t>(w * h));
  const auto at = [&](int u, int v) { return static_cast<std::size_t>(v) * w + u; };
  // Centre column, just below the horizon: looks at the wall x = 6 (3 m ahead).
  {
    const int u = w / 2, v = h / 2;
    const double az = kPi * (1.0 - 2.0 * (u + 0.5) / w);
    const double el = kPi / 2 - kPi * (v + 0.5) / h;
    EXPECT_NEAR(p.depth[at(u, v)], 3.0 / (std::cos(el) * std::cos(az)), 1e-5);
    EXPECT_EQ(p.labels[at(u, v)], kWall);
  }
  // A quarter of the way in: azimuth ~ +90 degrees, the robot's left, the wall y = 4 at 2 m.
  {
    const int u = w / 4, v = h / 2;
    const double az = kPi * (1.0 - 2.0 * (u + 0.5) / w);
    const double el = kPi / 2 - kPi * (v + 0.5) / h;
    EXPECT_NEAR(p.depth[at(u, v)], 2.0 / (std::cos(el) * std::sin(az)), 1e-5);
  }
  // The bottom row looks almost straight down: depth ~ camera height, floor.
  {
    const double el = kPi / 2 - kPi * (h - 0.5) / h;
    EXPECT_NEAR(p.depth[at(0, h - 1)], 0.8 / std::sin(-el), 1e-5);
    EXPECT_NEAR(p.depth[at(0, h - 1)], 0.8, 1e-4);
    EXPECT_EQ(p.labels[at(0, h - 1)], kFloor);
  }
  // The top row looks at the ceiling, 1.7 m up.
  EXPECT_NEAR(p.depth[at(7, 0)], 1.7, 1e-4);
  EXPECT_EQ(p.labels[at(7, 0)], kCeiling);
}

TEST(RayCaster, YawTurnsTheView) {
  Scene s = centred_room();
  s.camera.yaw = kPi / 2;  // forward is now +y: the wall 2 m away
  const int w = 64, h = 32;
  const Panorama p = render(s, w, h);
  const int u = w / 2, v = h / 2;
  const double az = kPi * (1.0 - 2.0 * (u + 0.5) / w);
  const double el = kPi / 2 - kPi * (v + 0.5) / h;
  EXPECT_NEAR(p.depth[static_cast<std::size_t>(v) * w + u], 2.0 / (std::cos(el) * std::cos(az)),
              1e-5);
}

TEST(RayCaster, ObjectsAndWallPatchesGiveTheirLabels) {
  Scene s = centred_room();
  // A low table 0.9 m ahead, a door on wall 1 (x = 6, from y = 0 to 4) where the forward ray
  // meets it, and a column 1 m to the left.
  s.boxes.push_back({{3.9, 1.5, 0.0}, {4.4, 2.5, 0.5}, kTable, {}});
  s.patches.push_back({1, 1.5, 2.5, 0.0, 2.0, kDoor, {}});
  s.cylinders.push_back({3.0, 3.0, 0.25, 0.0, 1.5, kColumn, {}});
  const double* o = s.camera.position.data();
  const double down_ahead[3] = {1.0 / std::sqrt(2.0), 0.0, -1.0 / std::sqrt(2.0)};
  // Reaches the floor at x = 3.8, short of the table.
  const RayHit table = cast_ray(s, o, down_ahead);
  EXPECT_EQ(table.label, kFloor);
  EXPECT_NEAR(table.t, 0.8 * std::sqrt(2.0), 1e-12);
  const double ahead[3] = {1, 0, 0};
  const double low[3] = {0.96, 0.0, -0.28};  // unit: 0.96^2 + 0.28^2 = 1
  // Passes above the table's near edge (z = 0.54 at x = 3.9), meets its top at x = 4.03.
  const RayHit top = cast_ray(s, o, low);
  EXPECT_EQ(top.label, kTable);
  EXPECT_NEAR(top.t, 0.3 / 0.28, 1e-12);
  const RayHit door = cast_ray(s, o, ahead);
  EXPECT_EQ(door.label, kDoor);
  EXPECT_NEAR(door.t, 3.0, 1e-12);
  const double left[3] = {0, 1, 0};
  const RayHit column = cast_ray(s, o, left);
  EXPECT_EQ(column.label, kColumn);
  EXPECT_NEAR(column.t, 0.75, 1e-12);
}

}  // namespace
}  // namespace panonav::scenegen
