// SPDX-License-Identifier: Apache-2.0
// A footprint turns ranges into clearances: a 0.6 m x 0.4 m robot centred in the room is 0.3 m
// nearer the front wall than its centre is, and 0.2 m nearer the side walls.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "nav/footprint.hpp"
#include "nav/free_space.hpp"
#include "nav/free_space_config.hpp"
#include "nav/room_scene.hpp"

namespace panonav {
namespace {

nav::Footprint rectangle(float front, float back, float left, float right) {
  nav::Footprint f;
  f.count = 4;
  f.xy[0] = {front, left};
  f.xy[1] = {-back, left};
  f.xy[2] = {-back, -right};
  f.xy[3] = {front, -right};
  return f;
}

TEST(Footprint, ExtentOfARectangle) {
  const nav::Footprint f = rectangle(0.3f, 0.3f, 0.2f, 0.2f);
  EXPECT_NEAR(nav::footprint_extent(f, -0.01, 0.01), 0.3 / std::cos(0.01), 1e-6);
  EXPECT_NEAR(nav::footprint_extent(f, 1.56, 1.58), 0.2 / std::sin(1.56), 1e-6);
  // Any interval holding a corner reaches the corner.
  EXPECT_NEAR(nav::footprint_extent(f, 0.5, 0.7), std::hypot(0.3, 0.2), 1e-6);
  // Intervals that wrap around +-pi.
  EXPECT_NEAR(nav::footprint_extent(f, 3.1, 3.2), 0.3 / std::cos(std::numbers::pi - 3.2), 1e-6);
}

TEST(Footprint, InvalidFootprintsAreRefused) {
  nav::FreeSpaceOptions o;
  o.footprint = rectangle(0.3f, 0.3f, 0.2f, 0.2f);
  o.footprint.count = 2;
  EXPECT_FALSE(nav::FreeSpace::create(o, 64, 32).is_ok());
  o.footprint = rectangle(0.3f, -0.1f, 0.2f, 0.2f);  // lies wholly ahead of the centre
  auto fs = nav::FreeSpace::create(o, 64, 32);
  ASSERT_FALSE(fs.is_ok());
  EXPECT_NE(fs.status().message().find("centre"), std::string::npos);
}

TEST(Footprint, ClearanceInARoom) {
  testing::Room room;
  room.front = 3.0;
  room.back = 2.0;
  room.left = 1.5;
  room.right = 2.5;
  const testing::Maps m = testing::render(room, testing::Pose{}, 512, 256);
  nav::FreeSpaceOptions o;
  o.percentile = 0.0f;
  o.footprint = rectangle(0.3f, 0.3f, 0.2f, 0.2f);
  auto fs = nav::FreeSpace::create(o, 512, 256);
  ASSERT_TRUE(fs.is_ok()) << fs.status().to_string();
  SectorScan scan;
  ASSERT_TRUE(fs->compute(m.depth_view(), m.label_view(), scan).is_ok());
  // The footprint's extent is its farthest over the 5 degree sector: 0.3 / cos(2.5 deg) ahead.
  const double ahead = 0.3 / std::cos(2.5 * std::numbers::pi / 180);
  const double side = 0.2 / std::cos(2.5 * std::numbers::pi / 180);
  EXPECT_NEAR(scan.sectors[0].range_m, 3.0 - ahead, 2e-3);
  EXPECT_NEAR(scan.sectors[18].range_m, 1.5 - side, 2e-3);
  EXPECT_NEAR(scan.sectors[36].range_m, 2.0 - ahead, 2e-3);
  EXPECT_NEAR(scan.sectors[54].range_m, 2.5 - side, 2e-3);
}

TEST(Footprint, ReadFromTheConfigFile) {
  auto o = nav::parse_free_space_config("footprint = 0.3,0.2 -0.3,0.2 -0.3,-0.2 0.3,-0.2\n", "f");
  ASSERT_TRUE(o.is_ok()) << o.status().to_string();
  ASSERT_EQ(o->footprint.count, 4);
  EXPECT_FLOAT_EQ(o->footprint.xy[2][0], -0.3f);
  EXPECT_FLOAT_EQ(o->footprint.xy[2][1], -0.2f);
  auto bad = nav::parse_free_space_config("footprint = 0.3;0.2 1,1 2,2\n", "f");
  ASSERT_FALSE(bad.is_ok());
  EXPECT_NE(bad.status().message().find("'footprint'"), std::string::npos);
  auto outside = nav::parse_free_space_config("footprint = 1,1 2,1 2,2\n", "f");
  ASSERT_FALSE(outside.is_ok());
  EXPECT_NE(outside.status().message().find("footprint must contain"), std::string::npos);
}

}  // namespace
}  // namespace panonav
