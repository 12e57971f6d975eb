// SPDX-License-Identifier: Apache-2.0
// The LaserScan view of a scan: REP 117 conventions and the [-pi, pi) ordering.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "panonav/sectors.hpp"

namespace panonav {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

SectorScan four_sectors() {
  SectorScan s;
  s.count = 4;
  s.angle_increment_rad = kPi / 2;
  s.sectors[0] = {2.0f, SectorState::kObstacle};
  s.sectors[1] = {10.0f, SectorState::kFree};
  s.sectors[2] = {4.0f, SectorState::kFree};
  s.sectors[3] = {0.0f, SectorState::kUnknown};
  return s;
}

TEST(LaserScan, RunsFromBehindCounterClockwiseWithRep117Values) {
  const LaserScan ls = to_laser_scan(four_sectors(), 10.0f);
  ASSERT_EQ(ls.count, 4);
  EXPECT_FLOAT_EQ(ls.angle_min, -kPi);
  EXPECT_FLOAT_EQ(ls.angle_increment, kPi / 2);
  EXPECT_FLOAT_EQ(ls.ranges[0], 4.0f);    // behind: free but seen only to 4 m
  EXPECT_TRUE(std::isnan(ls.ranges[1]));  // right: unknown
  EXPECT_FLOAT_EQ(ls.ranges[2], 2.0f);    // forward: obstacle
  EXPECT_TRUE(std::isinf(ls.ranges[3]));  // left: free to the cap
  EXPECT_GT(ls.ranges[3], 0.0f);
}

TEST(LaserScan, OddCountsStartHalfAScanBack) {
  SectorScan s;
  s.count = 3;
  s.angle_increment_rad = 2 * kPi / 3;
  for (int i = 0; i < 3; ++i) s.sectors[i] = {static_cast<float>(i + 1), SectorState::kObstacle};
  const LaserScan ls = to_laser_scan(s, 10.0f);
  EXPECT_FLOAT_EQ(ls.angle_min, -2 * kPi / 3);
  EXPECT_FLOAT_EQ(ls.ranges[0], 3.0f);
  EXPECT_FLOAT_EQ(ls.ranges[1], 1.0f);
  EXPECT_FLOAT_EQ(ls.ranges[2], 2.0f);
}

TEST(LaserScan, StateNames) {
  EXPECT_STREQ(sector_state_name(SectorState::kFree), "free");
  EXPECT_STREQ(sector_state_name(SectorState::kObstacle), "obstacle");
  EXPECT_STREQ(sector_state_name(SectorState::kUnknown), "unknown");
}

}  // namespace
}  // namespace panonav
