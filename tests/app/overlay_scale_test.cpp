// SPDX-License-Identifier: Apache-2.0
// The overlay's scales against values worked out by hand: the ring spacing, the plot's rim with
// and without a footprint, and the depth colour bar's ends.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "app/overlay_scale.hpp"
#include "app/scan_summary.hpp"

namespace panonav::app {
namespace {

SectorScan scan_of(int count, float range_m, SectorState state) {
  SectorScan s;
  s.count = count;
  s.angle_increment_rad = static_cast<float>(2.0 * std::numbers::pi / count);
  for (int i = 0; i < count; ++i) s.sectors[static_cast<std::size_t>(i)] = {range_m, state};
  return s;
}

TEST(OverlayScale, RingStepIsTheSmallestRoundStepWithAtMostFiveRings) {
  const struct {
    double farthest, step;
  } cases[] = {{0.01, 0.5}, {0.5, 0.5},  {2.4, 0.5},  {2.5, 0.5},  {2.6, 1.0},   {5.0, 1.0},
               {5.1, 2.0},  {10.0, 2.0}, {10.1, 5.0}, {25.0, 5.0}, {26.0, 10.0}, {240.0, 50.0}};
  for (const auto& c : cases) EXPECT_DOUBLE_EQ(nice_ring_step(c.farthest), c.step) << c.farthest;
  EXPECT_DOUBLE_EQ(nice_ring_step(0.0), 0.5);
  EXPECT_DOUBLE_EQ(nice_ring_step(-3.0), 0.5);
  EXPECT_DOUBLE_EQ(nice_ring_step(std::numeric_limits<double>::quiet_NaN()), 0.5);
  EXPECT_DOUBLE_EQ(nice_ring_step(std::numeric_limits<double>::infinity()), 0.5);
}

TEST(OverlayScale, AxisStepFromZero) {
  EXPECT_DOUBLE_EQ(nice_axis_step(29.5, 5), 10.0);  // 0, 10, 20, 30
  EXPECT_DOUBLE_EQ(nice_axis_step(7.0, 10), 1.0);
  EXPECT_DOUBLE_EQ(nice_axis_step(0.9, 5), 0.2);
  EXPECT_DOUBLE_EQ(nice_axis_step(0.0, 5), 1.0);
}

TEST(OverlayScale, PlotReachesTheFarthestKnownSectorOnly) {
  SectorScan s = scan_of(72, 1.0f, SectorState::kObstacle);
  s.sectors[10] = {3.2f, SectorState::kFree};
  s.sectors[20] = {50.0f, SectorState::kUnknown};  // an unknown range is no distance
  const PolarScale p = polar_scale(s, Footprint{});
  EXPECT_DOUBLE_EQ(p.ring_step_m, 1.0);
  EXPECT_EQ(p.rings, 4);
  EXPECT_DOUBLE_EQ(p.radius_m, 4.0);

  const PolarScale unknown = polar_scale(scan_of(8, 7.0f, SectorState::kUnknown), Footprint{});
  EXPECT_DOUBLE_EQ(unknown.radius_m, 0.5);
  EXPECT_EQ(unknown.rings, 1);
}

TEST(OverlayScale, FootprintExtentIsAddedBackToClearances) {
  // A 0.6 m square about the centre: straight ahead it reaches 0.3 m, to the corner 0.42 m.
  Footprint fp;
  fp.count = 4;
  fp.xy[0] = {0.3f, 0.3f};
  fp.xy[1] = {-0.3f, 0.3f};
  fp.xy[2] = {-0.3f, -0.3f};
  fp.xy[3] = {0.3f, -0.3f};
  const SectorScan s = scan_of(72, 1.0f, SectorState::kObstacle);
  // Sector 0 spans +-2.5 degrees: the front edge's farthest point is 0.3 / cos(2.5 deg).
  EXPECT_NEAR(sector_radius_m(s, fp, 0), 1.0 + 0.3 / std::cos(2.5 * std::numbers::pi / 180.0),
              1e-3);
  // Sector 9 (45 degrees) holds the corner.
  EXPECT_NEAR(sector_radius_m(s, fp, 9), 1.0 + 0.3 * std::sqrt(2.0), 1e-3);
  EXPECT_DOUBLE_EQ(sector_radius_m(s, Footprint{}, 9), 1.0);
  EXPECT_DOUBLE_EQ(polar_scale(s, fp).radius_m, 1.5);  // 1.42 m with 0.5 m rings
}

TEST(OverlayScale, DepthBarSpansThe2ndTo98thPercentileRounded) {
  // 1000 depths evenly from 0.5 to 5.5 m: the 2nd percentile is 0.6 m, the 98th 5.4 m, so a
  // 1 m tick gives 0..6 m (0.5 m would need ten intervals). Invalid depths and a few far
  // outliers (below 2 %) must not move it.
  std::vector<float> d;
  for (int i = 0; i < 1000; ++i) d.push_back(0.5f + 5.0f * static_cast<float>(i) / 999.0f);
  for (float bad : {0.0f, -1.0f, std::numeric_limits<float>::quiet_NaN(),
                    std::numeric_limits<float>::infinity()}) {
    for (int k = 0; k < 50; ++k) d.push_back(bad);
  }
  for (int k = 0; k < 10; ++k) d.push_back(100.0f);
  const DepthView view{d.data(), static_cast<int>(d.size()), 1, d.size()};
  const DepthBar bar = depth_bar_range(view, 1.0f);
  EXPECT_FLOAT_EQ(bar.lo_m, 0.0f);
  EXPECT_FLOAT_EQ(bar.hi_m, 6.0f);
  EXPECT_FLOAT_EQ(bar.tick_m, 1.0f);
  EXPECT_EQ(bar.valid_pixels, 1010);

  // Twice the depth (a floor-fitted scale of 2): 1.2..10.8 m, 2 m ticks, 0..12 m.
  const DepthBar scaled = depth_bar_range(view, 2.0f);
  EXPECT_FLOAT_EQ(scaled.lo_m, 0.0f);
  EXPECT_FLOAT_EQ(scaled.hi_m, 12.0f);
  EXPECT_FLOAT_EQ(scaled.tick_m, 2.0f);
}

TEST(OverlayScale, DepthBarOfANarrowRangeDoesNotStartAtZero) {
  // A close-up 2.2..2.8 m: 0.1 m ticks, 2.2..2.8 m.
  std::vector<float> d;
  for (int i = 0; i <= 600; ++i) d.push_back(2.2f + 0.6f * static_cast<float>(i) / 600.0f);
  const DepthBar bar = depth_bar_range({d.data(), static_cast<int>(d.size()), 1, d.size()}, 1.0f);
  EXPECT_NEAR(bar.lo_m, 2.2f, 1e-5);
  EXPECT_NEAR(bar.hi_m, 2.8f, 1e-5);
  EXPECT_NEAR(bar.tick_m, 0.1f, 1e-6);
}

TEST(OverlayScale, DepthBarWithoutValidDepth) {
  std::vector<float> d(64, 0.0f);
  const DepthBar bar = depth_bar_range({d.data(), 8, 8, 8}, 1.0f);
  EXPECT_EQ(bar.valid_pixels, 0);
  EXPECT_FLOAT_EQ(bar.lo_m, 0.0f);
  EXPECT_FLOAT_EQ(bar.hi_m, 1.0f);
}

TEST(ScanSummary, NearestObstacleAndBearing) {
  SectorScan s = scan_of(72, 2.0f, SectorState::kFree);
  EXPECT_FALSE(nearest_obstacle(s).has_value());
  s.sectors[24] = {0.79f, SectorState::kObstacle};  // 120 degrees, to the left behind
  s.sectors[60] = {0.79f, SectorState::kObstacle};  // -60 degrees: a tie goes to the lower index
  s.sectors[50] = {1.5f, SectorState::kObstacle};
  s.sectors[3] = {0.1f, SectorState::kUnknown};
  const auto n = nearest_obstacle(s);
  ASSERT_TRUE(n.has_value());
  EXPECT_EQ(n->sector, 24);
  EXPECT_FLOAT_EQ(n->range_m, 0.79f);
  EXPECT_NEAR(n->bearing_deg, 120.0, 1e-4);
  EXPECT_NEAR(bearing_deg(s, 60), -60.0, 1e-4);
  EXPECT_NEAR(bearing_deg(s, 36), 180.0, 1e-4);  // behind is +180, not -180
  const SectorCounts c = count_sectors(s);
  EXPECT_EQ(c.obstacle, 3);
  EXPECT_EQ(c.unknown, 1);
  EXPECT_EQ(c.free, 68);
}

}  // namespace
}  // namespace panonav::app
