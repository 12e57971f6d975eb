// SPDX-License-Identifier: Apache-2.0
// Exact sectors against distances worked out from the room's walls and a few objects.
#include "sector_truth.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "scene.hpp"

namespace panonav::scenegen {
namespace {

constexpr double kPi = std::numbers::pi;

Scene room_6x4(double yaw) {
  Camera cam;
  cam.position = {3.0, 2.0, 0.8};
  cam.yaw = yaw;
  return empty_room(6.0, 4.0, 2.5, cam);
}

// Horizontal distance from (3, 2) to the 6 x 4 room's boundary along world azimuth `a`.
double wall_range(double a) {
  double r = std::numeric_limits<double>::infinity();
  const double c = std::cos(a), s = std::sin(a);
  if (c > 1e-12) r = std::min(r, 3.0 / c);
  if (c < -1e-12) r = std::min(r, -3.0 / c);
  if (s > 1e-12) r = std::min(r, 2.0 / s);
  if (s < -1e-12) r = std::min(r, -2.0 / s);
  return r;
}

TEST(SectorTruth, EmptyRoomSectorsAreTheNearestWallPointInEachSector) {
  for (double yaw : {0.0, 0.3, -2.0}) {
    const Scene s = room_6x4(yaw);
    const SectorTruthOptions o;
    const auto sectors = exact_sectors(s, o);
    ASSERT_EQ(sectors.size(), 72u);
    for (int i = 0; i < 72; ++i) {
      // The range along a wall grows away from its foot, so the minimum over the sector is at
      // the foot when the sector holds it, else at the sector edge nearer to it; a dense sweep
      // finds it without that reasoning.
      const double c = yaw + i * 2 * kPi / 72, half = kPi / 72;
      double expected = std::numeric_limits<double>::infinity();
      for (int k = 0; k <= 4000; ++k)
        expected = std::min(expected, wall_range(c - half + k * half / 2000));
      EXPECT_TRUE(sectors[i].obstacle) << i;
      EXPECT_NEAR(sectors[i].range_m, expected, 1e-6) << "yaw " << yaw << " sector " << i;
    }
  }
}

TEST(SectorTruth, SectorsAreCountedFromTheRobotsForwardAxis) {
  const auto ahead = exact_sectors(room_6x4(0.0), {});
  EXPECT_DOUBLE_EQ(ahead[0].range_m, 3.0);   // +x wall
  EXPECT_DOUBLE_EQ(ahead[18].range_m, 2.0);  // left: +y wall
  EXPECT_DOUBLE_EQ(ahead[36].range_m, 3.0);
  EXPECT_DOUBLE_EQ(ahead[54].range_m, 2.0);
  const auto turned = exact_sectors(room_6x4(kPi / 2), {});
  EXPECT_DOUBLE_EQ(turned[0].range_m, 2.0);
  EXPECT_DOUBLE_EQ(turned[18].range_m, 3.0);
}

TEST(SectorTruth, FarWallsAreFreeAtMaxRange) {
  Camera cam;
  cam.position = {15.0, 15.0, 0.5};
  const Scene s = empty_room(30.0, 30.0, 3.0, cam);
  SectorTruthOptions o;
  o.max_range_m = 10.0;
  for (const SectorTruth& t : exact_sectors(s, o)) {
    EXPECT_FALSE(t.obstacle);
    EXPECT_EQ(t.range_m, 10.0);
  }
}

TEST(SectorTruth, OnlyObjectsInTheHeightBandCount) {
  Scene s = room_6x4(0.0);
  s.boxes.push_back({{4.0, 1.9, 0.0}, {4.5, 2.1, 0.5}, kClutter, {}});   // 1 m ahead
  s.boxes.push_back({{3.9, 1.0, 2.2}, {4.1, 3.0, 2.5}, kBeam, {}});      // above the robot
  s.boxes.push_back({{3.5, 1.0, 0.0}, {3.6, 3.0, 0.02}, kClutter, {}});  // a rug, too low
  s.cylinders.push_back({3.0, 3.5, 0.2, 0.0, 0.9, kChair, {}});          // 1.3 m to the left
  s.cylinders.push_back({1.5, 2.0, 0.2, 1.2, 2.5, kClutter, {}});        // behind, too high
  const auto t = exact_sectors(s, {});
  EXPECT_TRUE(t[0].obstacle);
  EXPECT_DOUBLE_EQ(t[0].range_m, 1.0);
  EXPECT_NEAR(t[18].range_m, 1.3, 1e-12);
  EXPECT_DOUBLE_EQ(t[36].range_m, 3.0);
  // The box is 0.2 m wide: at 1 m it spans atan(0.1) = 5.7 degrees each side, so sector 1
  // (2.5..7.5 degrees) sees its front face at 1 / cos(2.5 degrees).
  EXPECT_NEAR(t[1].range_m, 1.0 / std::cos(2.5 * kPi / 180), 1e-9);
}

TEST(SectorTruth, OneSectorCoversTheWholeCircle) {
  SectorTruthOptions o;
  o.sectors = 1;
  const auto t = exact_sectors(room_6x4(0.4), o);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_DOUBLE_EQ(t[0].range_m, 2.0);
}

}  // namespace
}  // namespace panonav::scenegen
