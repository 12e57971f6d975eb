// SPDX-License-Identifier: Apache-2.0
// The temporal filter delays opening space and never delays closing it or hides unknown.
#include <gtest/gtest.h>

#include "nav/free_space.hpp"
#include "nav/room_scene.hpp"
#include "nav/temporal_filter.hpp"

namespace panonav {
namespace {

SectorScan one(float range, SectorState state) {
  SectorScan s;
  s.count = 1;
  s.angle_increment_rad = 6.2831853f;
  s.sectors[0] = {range, state};
  return s;
}

TEST(TemporalFilter, OpensGraduallyClosesAtOnceAndNeverHoldsUnknown) {
  SectorScan prev = one(1.0f, SectorState::kObstacle);
  SectorScan cur = one(5.0f, SectorState::kFree);
  nav::apply_temporal_filter(0.5f, prev, cur);
  EXPECT_FLOAT_EQ(cur.sectors[0].range_m, 3.0f);
  EXPECT_EQ(cur.sectors[0].state, SectorState::kFree);
  prev = cur;
  cur = one(5.0f, SectorState::kFree);
  nav::apply_temporal_filter(0.5f, prev, cur);
  EXPECT_FLOAT_EQ(cur.sectors[0].range_m, 4.0f);
  prev = cur;
  cur = one(0.5f, SectorState::kObstacle);
  nav::apply_temporal_filter(0.5f, prev, cur);
  EXPECT_FLOAT_EQ(cur.sectors[0].range_m, 0.5f);
  prev = cur;
  cur = one(0.0f, SectorState::kUnknown);
  nav::apply_temporal_filter(0.5f, prev, cur);
  EXPECT_EQ(cur.sectors[0].state, SectorState::kUnknown);
  prev = cur;
  cur = one(6.0f, SectorState::kFree);  // after unknown: nothing to smooth against
  nav::apply_temporal_filter(0.5f, prev, cur);
  EXPECT_FLOAT_EQ(cur.sectors[0].range_m, 6.0f);
  SectorScan other = one(1.0f, SectorState::kFree);
  other.count = 2;
  cur = one(6.0f, SectorState::kFree);
  nav::apply_temporal_filter(0.5f, other, cur);  // another sector count: no history
  EXPECT_FLOAT_EQ(cur.sectors[0].range_m, 6.0f);
}

TEST(TemporalFilter, FreeSpaceAppliesItWhenEnabled) {
  testing::Room near_room;  // walls at 3 m
  testing::Room far_room;
  far_room.front = far_room.back = far_room.left = far_room.right = 5.0;
  const testing::Maps near_maps = testing::render(near_room, testing::Pose{}, 256, 128);
  const testing::Maps far_maps = testing::render(far_room, testing::Pose{}, 256, 128);
  nav::FreeSpaceOptions o;
  o.percentile = 0.0f;
  o.temporal_alpha = 0.5f;
  auto fs = nav::FreeSpace::create(o, 256, 128);
  ASSERT_TRUE(fs.is_ok());
  SectorScan scan;
  ASSERT_TRUE(fs->compute(near_maps.depth_view(), near_maps.label_view(), scan).is_ok());
  EXPECT_NEAR(scan.sectors[0].range_m, 3.0, 2e-3);
  ASSERT_TRUE(fs->compute(far_maps.depth_view(), far_maps.label_view(), scan).is_ok());
  EXPECT_NEAR(scan.sectors[0].range_m, 4.0, 3e-3);  // half way from 3 to 5
  fs->reset_history();
  ASSERT_TRUE(fs->compute(far_maps.depth_view(), far_maps.label_view(), scan).is_ok());
  EXPECT_NEAR(scan.sectors[0].range_m, 5.0, 3e-3);
}

}  // namespace
}  // namespace panonav
