// SPDX-License-Identifier: Apache-2.0
// The fusion rule table of docs/SECTORS.md, row by row, and the scale fit's robustness.
#include <gtest/gtest.h>

#include <vector>

#include "nav/depth_scale.hpp"
#include "nav/sector_fusion.hpp"

namespace panonav {
namespace {

using nav::BoundaryEvidence;
using nav::DepthEvidence;
using nav::SectorSource;

DepthEvidence depth(int obstacles, float obstacle_m, int floors = 50) {
  DepthEvidence d;
  d.valid_pixels = 100;
  d.obstacle_pixels = obstacles;
  d.obstacle_m = obstacle_m;
  d.nearest_m = obstacle_m;
  d.floor_pixels = floors;
  return d;
}

BoundaryEvidence ends(float last, float next) {
  return {7, last, next, false};
}

BoundaryEvidence open(float last) {
  return {7, last, 1e9f, true};
}

void expect(const nav::FusedSector& f, SectorState state, float range, SectorSource source) {
  EXPECT_EQ(f.sector.state, state);
  EXPECT_FLOAT_EQ(f.sector.range_m, range);
  EXPECT_EQ(f.source, source);
}

TEST(SectorFusion, RuleTable) {
  const nav::FusionRules r;  // max range 10, ratio 1.5, 20 valid, 3 obstacle, 3 floor pixels
  // 1. Too few valid depth pixels: unknown whatever the boundary says.
  DepthEvidence few = depth(0, 0);
  few.valid_pixels = 19;
  expect(fuse_sector(open(50), few, r), SectorState::kUnknown, 0, SectorSource::kNoEvidence);
  // 2-3. No boundary column (all body): depth obstacles only; never free.
  expect(fuse_sector({}, depth(5, 2), r), SectorState::kObstacle, 2, SectorSource::kDepth);
  expect(fuse_sector({}, depth(0, 0), r), SectorState::kUnknown, 0, SectorSource::kNoEvidence);
  // 4. Floor to the horizon (or past max range), no depth obstacle, floor in depth: free up to
  // where the boundary is, capped by max range. Without floor in depth: unknown.
  expect(fuse_sector(open(40), depth(2, 1), r), SectorState::kFree, 10, SectorSource::kBoundary);
  expect(fuse_sector(open(8), depth(0, 0), r), SectorState::kFree, 8, SectorSource::kBoundary);
  expect(fuse_sector(ends(12, 13), depth(0, 0), r), SectorState::kFree, 10,
         SectorSource::kBoundary);
  expect(fuse_sector(open(40), depth(0, 0, 2), r), SectorState::kUnknown, 0,
         SectorSource::kNoEvidence);
  // 5. Floor to the horizon but an obstacle in depth: the obstacle.
  expect(fuse_sector(open(40), depth(3, 1.2f), r), SectorState::kObstacle, 1.2f,
         SectorSource::kDepth);
  // 6. The floor ends, depth sees nothing standing: obstacle where the floor ends.
  expect(fuse_sector(ends(2, 2.2f), depth(0, 0), r), SectorState::kObstacle, 2,
         SectorSource::kBoundary);
  // 7. Both, within the ratio: depth's range, but not past the pixel above the boundary.
  expect(fuse_sector(ends(2, 2.2f), depth(9, 2.1f), r), SectorState::kObstacle, 2.1f,
         SectorSource::kBoth);
  expect(fuse_sector(ends(2, 2.2f), depth(9, 2.9f), r), SectorState::kObstacle, 2.2f,
         SectorSource::kBoth);
  expect(fuse_sector(ends(2, 2.2f), depth(9, 1.4f), r), SectorState::kObstacle, 1.4f,
         SectorSource::kBoth);
  // 8. Depth's percentile far beyond the boundary, but its nearest points (a leg among a
  // wall's points) stand at it: both.
  DepthEvidence leg = depth(900, 3.5f);
  leg.nearest_m = 2.1f;
  expect(fuse_sector(ends(2, 2.2f), leg, r), SectorState::kObstacle, 2.1f, SectorSource::kBoth);
  leg.nearest_m = 3.2f;
  expect(fuse_sector(ends(2, 2.2f), leg, r), SectorState::kObstacle, 2, SectorSource::kDisagree);
  // 9. Both, beyond the disagreement ratio either way, within the unknown ratio (4): the
  // nearer of the two, an obstacle, never free.
  expect(fuse_sector(ends(2, 2.2f), depth(9, 3.1f), r), SectorState::kObstacle, 2,
         SectorSource::kDisagree);
  expect(fuse_sector(ends(2, 2.2f), depth(9, 1.3f), r), SectorState::kObstacle, 1.3f,
         SectorSource::kDisagree);
  expect(fuse_sector(ends(2, 2.2f), depth(9, 7.9f), r), SectorState::kObstacle, 2,
         SectorSource::kDisagree);
  // 10. Further apart than the unknown ratio either way: one input failed outright, unknown.
  expect(fuse_sector(ends(2, 2.2f), depth(9, 8.1f), r), SectorState::kUnknown, 0,
         SectorSource::kDisagree);
  expect(fuse_sector(ends(2, 2.2f), depth(9, 0.49f), r), SectorState::kUnknown, 0,
         SectorSource::kDisagree);
  // unknown_ratio = disagreement_ratio: every disagreement is unknown.
  nav::FusionRules strict = r;
  strict.unknown_ratio = strict.disagreement_ratio;
  expect(fuse_sector(ends(2, 2.2f), depth(9, 3.1f), strict), SectorState::kUnknown, 0,
         SectorSource::kDisagree);
  expect(fuse_sector(ends(2, 2.2f), depth(9, 1.3f), strict), SectorState::kUnknown, 0,
         SectorSource::kDisagree);
  EXPECT_STREQ(nav::sector_source_name(SectorSource::kDisagree), "disagree");
}

TEST(DepthScale, MedianIgnoresAMinorityOfOutliers) {
  std::vector<float> r;
  for (int i = 0; i < 600; ++i) r.push_back(1.3f * (1.0f + 0.01f * ((i % 11) - 5)));
  for (int i = 0; i < 400; ++i) r.push_back(0.2f + 0.01f * i);  // a box, a wall foot, ...
  const nav::ScaleFit f = nav::fit_depth_scale(r.data(), static_cast<int>(r.size()), 100);
  ASSERT_TRUE(f.ok);
  EXPECT_NEAR(f.scale, 1.3f, 0.05f);
  EXPECT_FALSE(nav::fit_depth_scale(r.data(), 50, 100).ok);
}

}  // namespace
}  // namespace panonav
