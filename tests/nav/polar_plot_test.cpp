// SPDX-License-Identifier: Apache-2.0
// The polar plot puts each sector where a reader expects it (forward up, left left) and fills
// it out to its range in its state's colour.
#include <gtest/gtest.h>

#include <cstring>
#include <numbers>
#include <vector>

#include "nav/polar_plot.hpp"

namespace panonav {
namespace {

constexpr int kSize = 200;  // 10 m half width: 10 pixels per metre

struct Canvas {
  std::vector<std::uint8_t> px = std::vector<std::uint8_t>(kSize * kSize * 3);
  vision::MutableImageView view() { return {px.data(), kSize, kSize, kSize * 3}; }
  bool is(int col, int row, const std::uint8_t (&c)[3]) const {
    return std::memcmp(&px[(static_cast<std::size_t>(row) * kSize + col) * 3], c, 3) == 0;
  }
};

TEST(PolarPlot, SectorsAppearWhereTheyPoint) {
  SectorScan scan;
  scan.count = 4;
  scan.angle_increment_rad = std::numbers::pi_v<float> / 2;
  scan.sectors[0] = {5.0f, SectorState::kObstacle};  // forward: up
  scan.sectors[1] = {3.0f, SectorState::kFree};      // left: image left
  scan.sectors[2] = {0.0f, SectorState::kUnknown};   // behind: down
  scan.sectors[3] = {10.0f, SectorState::kFree};     // right: image right
  Canvas c;
  ASSERT_TRUE(nav::draw_polar_plot(scan, 10.0f, c.view()).is_ok());
  using C = nav::PlotColours;
  const int mid = kSize / 2;
  EXPECT_TRUE(c.is(mid, mid - 25, C::kObstacle));     // 2.45 m ahead
  EXPECT_TRUE(c.is(mid, mid - 49, C::kObstacleRim));  // 4.85 m ahead: the obstacle's edge
  EXPECT_TRUE(c.is(mid, mid - 93, C::kBackground));   // 9.25 m ahead, beyond the obstacle
  EXPECT_TRUE(c.is(mid, mid - 20, C::kRing));         // 1.95 m: the 2 m ring
  EXPECT_TRUE(c.is(mid - 25, mid, C::kFree));         // 2.45 m left
  EXPECT_TRUE(c.is(mid - 35, mid, C::kBackground));   // 3.45 m left, beyond the floor seen
  EXPECT_TRUE(c.is(mid, mid + 25, C::kUnknown));      // behind
  EXPECT_TRUE(c.is(mid + 45, mid, C::kFree));         // 4.55 m right
  EXPECT_TRUE(c.is(2, 2, C::kBackground));            // a corner: beyond max range
}

TEST(PolarPlot, BadArgumentsAreErrors) {
  SectorScan scan;
  Canvas c;
  EXPECT_FALSE(nav::draw_polar_plot(scan, 10.0f, c.view()).is_ok());  // no sectors
  scan.count = 4;
  scan.angle_increment_rad = 1.0f;
  vision::MutableImageView wide = c.view();
  wide.height = kSize / 2;
  EXPECT_FALSE(nav::draw_polar_plot(scan, 10.0f, wide).is_ok());
  EXPECT_FALSE(nav::draw_polar_plot(scan, 0.0f, c.view()).is_ok());
}

}  // namespace
}  // namespace panonav
