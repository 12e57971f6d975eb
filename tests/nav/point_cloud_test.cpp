// SPDX-License-Identifier: Apache-2.0
// nav::depth_to_points on rooms ray-cast exactly (room_scene.hpp writes its own camera model
// from docs/SECTORS.md): every point must lie on the surface its label names, in the robot
// frame, for level and for tilted, yawed and offset mounts; depth the wrong scale, scaled by
// FreeSpace's own fit, must give the same points.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "nav/free_space.hpp"
#include "nav/point_cloud.hpp"
#include "nav/room_scene.hpp"

namespace panonav {
namespace {

using testing::Maps;
using testing::Pose;
using testing::Room;

constexpr int kW = 256, kH = 128;

double deg(double d) {
  return d * std::numbers::pi / 180.0;
}

Room room() {
  Room r;
  r.front = 3.0;
  r.left = 1.5;
  r.back = 2.0;
  r.right = 2.5;
  return r;
}

// The mount a Pose stands for: the robot at the world's origin, facing +x.
nav::FreeSpaceOptions mount_of(const Pose& p) {
  nav::FreeSpaceOptions o;
  o.mount_height_m = static_cast<float>(p.z);
  o.roll_rad = static_cast<float>(p.roll);
  o.pitch_rad = static_cast<float>(p.pitch);
  o.yaw_rad = static_cast<float>(p.yaw);
  o.offset_x_m = static_cast<float>(p.x);
  o.offset_y_m = static_cast<float>(p.y);
  return o;
}

std::vector<nav::CloudPoint> cloud(const nav::FreeSpaceOptions& o, const Maps& m, float scale,
                                   float max_range = 0.0f) {
  std::vector<nav::CloudPoint> points;
  const Status s = nav::depth_to_points(o, m.depth_view(), scale, max_range, &points);
  EXPECT_TRUE(s.is_ok()) << s.to_string();
  return points;
}

// Each point's distance from the surface its pixel's label names (walls: the nearest wall).
double surface_error(const Room& r, const nav::CloudPoint& p, std::uint8_t label) {
  switch (label) {
    case testing::kFloor:
      return std::fabs(p.z);
    case testing::kCeiling:
      return std::fabs(p.z - r.ceiling);
    case testing::kWall:
      return std::min({std::fabs(p.x - r.front), std::fabs(p.x + r.back), std::fabs(p.y - r.left),
                       std::fabs(p.y + r.right)});
    default:
      return std::numeric_limits<double>::infinity();
  }
}

void expect_on_the_room(const Pose& pose) {
  const Room r = room();
  const Maps m = render(r, pose, kW, kH);
  const std::vector<nav::CloudPoint> points = cloud(mount_of(pose), m, 1.0f);
  ASSERT_EQ(points.size(), m.depth.size());  // a closed room: every pixel hits something
  int floor = 0;
  double worst = 0;
  for (const nav::CloudPoint& p : points) {
    const std::uint8_t label = m.labels[p.pixel];
    worst = std::max(worst, surface_error(r, p, label));
    if (label == testing::kFloor) ++floor;
    // Inside the room, whichever surface.
    EXPECT_LE(p.x, r.front + 1e-3);
    EXPECT_GE(p.x, -r.back - 1e-3);
    EXPECT_LE(p.y, r.left + 1e-3);
    EXPECT_GE(p.y, -r.right - 1e-3);
  }
  EXPECT_LT(worst, 1e-4);  // float depth of a few metres
  EXPECT_GT(floor, kW * kH / 4);
}

TEST(PointCloud, LevelMountPutsEveryPointOnItsSurface) {
  expect_on_the_room(Pose{});
}

TEST(PointCloud, TiltedYawedOffsetMountIsUndone) {
  Pose pose;
  pose.x = 0.2;
  pose.y = -0.1;
  pose.z = 0.8;
  pose.roll = deg(-6);
  pose.pitch = deg(10);
  pose.yaw = deg(30);
  expect_on_the_room(pose);
}

TEST(PointCloud, TheWrongMountMisplacesThePoints) {
  // The check has teeth: the level mount on tilted depth puts the floor off z = 0.
  Pose pose;
  pose.pitch = deg(10);
  const Room r = room();
  const Maps m = render(r, pose, kW, kH);
  double worst = 0;
  for (const nav::CloudPoint& p : cloud(nav::FreeSpaceOptions{}, m, 1.0f)) {
    if (m.labels[p.pixel] == testing::kFloor) worst = std::max(worst, std::fabs(double{p.z}));
  }
  EXPECT_GT(worst, 0.05);
}

TEST(PointCloud, FreeSpacesScaleFitRestoresTooLongDepth) {
  Pose pose;
  pose.pitch = deg(4);
  pose.z = 0.6;
  const nav::FreeSpaceOptions o = mount_of(pose);
  const Maps exact = render(room(), pose, kW, kH);
  const Maps longer = exact.scaled(1.3f);
  auto fs = nav::FreeSpace::create(o, kW, kH);
  ASSERT_TRUE(fs.is_ok()) << fs.status().to_string();
  SectorScan scan;
  ASSERT_TRUE(fs->compute(longer.depth_view(), longer.label_view(), scan).is_ok());
  const float scale = fs->diagnostics().depth_scale;
  EXPECT_NEAR(scale, 1.0f / 1.3f, 1e-3f);

  const std::vector<nav::CloudPoint> want = cloud(o, exact, 1.0f);
  const std::vector<nav::CloudPoint> got = cloud(o, longer, scale);
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    ASSERT_EQ(got[i].pixel, want[i].pixel);
    const double range = std::hypot(want[i].x - o.offset_x_m, want[i].y - o.offset_y_m,
                                    want[i].z - o.mount_height_m);
    const double err = std::hypot(got[i].x - want[i].x, got[i].y - want[i].y, got[i].z - want[i].z);
    EXPECT_LT(err, 2e-3 * range) << i;
  }
}

TEST(PointCloud, UnusableDepthAndFarPixelsAreLeftOut) {
  Maps m = render(room(), Pose{}, kW, kH);
  m.depth[0] = std::numeric_limits<float>::quiet_NaN();
  m.depth[1] = std::numeric_limits<float>::infinity();
  m.depth[2] = 0.0f;
  m.depth[3] = -1.0f;
  const nav::FreeSpaceOptions o;
  const std::vector<nav::CloudPoint> all = cloud(o, m, 1.0f);
  EXPECT_EQ(all.size(), m.depth.size() - 4);
  EXPECT_EQ(all.front().pixel, 4u);

  // A max range on the scaled depth: scale 2 halves the reach in the map's own units.
  const std::vector<nav::CloudPoint> near = cloud(o, m, 2.0f, 4.0f);
  std::size_t expected = 0;
  for (float d : m.depth) expected += std::isfinite(d) && d > 0 && 2.0f * d <= 4.0f;
  EXPECT_EQ(near.size(), expected);
  EXPECT_LT(near.size(), all.size());
}

TEST(PointCloud, BadScaleOrMapIsRefused) {
  const Maps m = render(room(), Pose{}, 8, 4);
  std::vector<nav::CloudPoint> points;
  const nav::FreeSpaceOptions o;
  EXPECT_FALSE(nav::depth_to_points(o, m.depth_view(), 0.0f, 0.0f, &points).is_ok());
  EXPECT_FALSE(nav::depth_to_points(o, m.depth_view(), std::nanf(""), 0.0f, &points).is_ok());
  EXPECT_FALSE(nav::depth_to_points(o, vision::DepthView{}, 1.0f, 0.0f, &points).is_ok());
}

}  // namespace
}  // namespace panonav
