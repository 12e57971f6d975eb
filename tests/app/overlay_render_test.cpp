// SPDX-License-Identifier: Apache-2.0
// The replay overlay drawn for synthetic frames whose answers are known: where an obstacle at a
// given bearing and range must appear on the polar plot (REP 103, seen from above: forward up,
// the robot's left on the picture's left), which colours lie inside, that the nearest obstacle
// shows even 1 cm away, that the legend holds the classes present and only those, and that the
// depth bar follows the scene and the fitted scale.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include "app/overlay_renderer.hpp"

namespace panonav::app {
namespace {

constexpr int kW = 64, kH = 32;

struct Rgb {
  int r, g, b;
};

// Classified the way a person would name the colour, not by the renderer's constants.
bool reddish(Rgb c) {
  return c.r > 170 && c.g < 100 && c.b < 100;
}
bool greenish(Rgb c) {
  return c.g > c.r + 25 && c.g > c.b + 25;
}
bool greyish(Rgb c) {
  return std::abs(c.r - c.g) < 20 && std::abs(c.g - c.b) < 20 && c.r < 235 && c.r > 100;
}

struct Frame {
  std::vector<float> rgb = std::vector<float>(kW * kH * 3, 0.5f);
  std::vector<float> depth = std::vector<float>(kW * kH, 2.0f);
  std::vector<std::uint8_t> labels = std::vector<std::uint8_t>(kW * kH, 9);
  std::vector<std::string> names = {"<UNK>", "beam",    "board",  "bookcase", "ceiling",
                                    "chair", "clutter", "column", "door",     "floor",
                                    "sofa",  "table",   "wall",   "window"};
  SectorScan scan;
  FreeSpaceDiagnostics diagnostics;

  Frame() {
    scan.count = 72;
    scan.angle_increment_rad = static_cast<float>(2.0 * std::numbers::pi / 72);
    for (int i = 0; i < 72; ++i)
      scan.sectors[static_cast<std::size_t>(i)] = {2.0f, SectorState::kFree};
  }
  OverlayInputs inputs() const {
    OverlayInputs in;
    in.rgb = {rgb.data(), kW, kH, static_cast<std::size_t>(kW) * 3};
    in.outputs.depth = depth.data();
    in.outputs.labels = labels.data();
    in.outputs.width = kW;
    in.outputs.height = kH;
    in.outputs.classes = 14;
    in.scan = &scan;
    in.diagnostics = &diagnostics;
    in.class_names = names;
    in.caption = {"frame <1>.png", 1, 33333333, 12.5, "tiny.safetensors"};
    return in;
  }
};

struct Picture {
  RgbImage image;
  OverlayGeometry g;

  Rgb at(int x, int y) const {
    const std::uint8_t* p = image.data() + static_cast<std::size_t>(y) * image.row_stride() + 3 * x;
    return {p[0], p[1], p[2]};
  }
  // Where a point `range_m` out at `bearing_deg` (counter-clockwise from forward) lies, worked
  // out from the convention alone: forward is up (-y in the picture), left is left (-x).
  void where(double bearing_deg, double range_m, double* x, double* y) const {
    const double a = bearing_deg * std::numbers::pi / 180.0,
                 ppm = g.plot_radius_px / g.plot_radius_m;
    *x = g.plot_centre_x - range_m * std::sin(a) * ppm;
    *y = g.plot_centre_y - range_m * std::cos(a) * ppm;
  }
  // Any pixel within `r` pixels of the point that `pred` accepts.
  template <typename Pred>
  bool near(double bearing_deg, double range_m, int r, Pred pred) const {
    double x, y;
    where(bearing_deg, range_m, &x, &y);
    for (int dy = -r; dy <= r; ++dy) {
      for (int dx = -r; dx <= r; ++dx) {
        const int px = static_cast<int>(std::lround(x)) + dx,
                  py = static_cast<int>(std::lround(y)) + dy;
        if (px >= 0 && py >= 0 && px < image.width() && py < image.height() && pred(at(px, py))) {
          return true;
        }
      }
    }
    return false;
  }
  long count(Rgb c) const {
    long n = 0;
    for (int y = 0; y < image.height(); ++y) {
      for (int x = 0; x < image.width(); ++x) {
        const Rgb p = at(x, y);
        n += p.r == c.r && p.g == c.g && p.b == c.b;
      }
    }
    return n;
  }
};

Picture render(const Frame& f) {
  Picture p;
  const Status s = draw_overlay(f.inputs(), p.image, &p.g);
  EXPECT_TRUE(s.is_ok()) << s.to_string();
  return p;
}

// cairo's and fontconfig's process-wide caches freed after the last test, as the program does,
// so that the sanitised runs' leak check sees only panonav's own.
class ReleaseCaches : public ::testing::Environment {
 public:
  void TearDown() override { release_drawing_caches(); }
};
const ::testing::Environment* const kReleaseCaches =
    ::testing::AddGlobalTestEnvironment(new ReleaseCaches);

class OverlayRender : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!overlay_available()) GTEST_SKIP() << "built without cairo";
  }
};

TEST_F(OverlayRender, ObstaclesAppearAtTheirBearingAndRange) {
  Frame f;
  f.scan.sectors[24] = {1.5f, SectorState::kObstacle};  // 120 degrees: left, behind
  f.scan.sectors[63] = {3.0f, SectorState::kObstacle};  // -45 degrees: right, ahead
  for (int i = 30; i <= 35; ++i)
    f.scan.sectors[static_cast<std::size_t>(i)] = {0.0f, SectorState::kUnknown};
  const Picture p = render(f);
  ASSERT_EQ(p.image.width(), kOverlayWidth);
  ASSERT_EQ(p.image.height(), kOverlayHeight);
  // The farthest known range is 3 m: 1 m rings, rim at 3 m.
  EXPECT_DOUBLE_EQ(p.g.plot_radius_m, 3.0);
  EXPECT_DOUBLE_EQ(p.g.ring_step_m, 1.0);

  EXPECT_TRUE(p.near(120.0, 1.5, 3, reddish));
  EXPECT_TRUE(p.near(-45.0, 3.0, 3, reddish));
  // Mirrored (what a plot with left and right swapped, or clockwise angles, would show): free.
  EXPECT_FALSE(p.near(-120.0, 1.5, 3, reddish));
  EXPECT_FALSE(p.near(45.0, 3.0, 3, reddish));
  EXPECT_FALSE(p.near(60.0, 1.5, 3, reddish));
  // Free inside the obstacle's wedge and in the free sectors; the obstacle's far side is not.
  // (Off the dashed line to the nearest obstacle's marker, within the 5 degree wedge.)
  EXPECT_TRUE(p.near(120.0, 1.2, 2, greenish));
  EXPECT_FALSE(p.near(120.0, 1.8, 0, greenish));
  EXPECT_TRUE(p.near(-45.0, 2.5, 0, greenish));
  EXPECT_TRUE(p.near(0.0, 1.5, 0, greenish));
  EXPECT_TRUE(p.near(-120.0, 1.5, 0, greenish));
  EXPECT_FALSE(p.near(60.0, 2.5, 0, greenish));  // past the 2 m free range
  // Unknown (150..175 degrees) is grey across the whole radius, never green.
  EXPECT_TRUE(p.near(162.5, 1.0, 0, greyish) || p.near(162.5, 1.0, 1, greyish));
  EXPECT_TRUE(p.near(162.5, 2.7, 2, greyish));
  EXPECT_FALSE(p.near(162.5, 1.0, 2, greenish));
  // The nearest obstacle's marker: red at its place (over the line), the only obstacle so near.
  EXPECT_TRUE(p.near(120.0, 1.5, 1, reddish));
}

TEST_F(OverlayRender, NearestObstacleShowsEvenOneCentimetreAway) {
  Frame f;
  for (int i = 0; i < 72; ++i)
    f.scan.sectors[static_cast<std::size_t>(i)] = {0.0f, SectorState::kUnknown};
  f.scan.sectors[10] = {0.01f, SectorState::kObstacle};  // 50 degrees
  const Picture p = render(f);
  EXPECT_DOUBLE_EQ(p.g.plot_radius_m, 0.5);
  // At 0.01 m of a 0.5 m plot the point is a few pixels from the centre, under the robot's
  // glyph: the marker must still be there, red, and a few pixels across.
  int red = 0;
  double x, y;
  p.where(50.0, 0.01, &x, &y);
  for (int dy = -6; dy <= 6; ++dy) {
    for (int dx = -6; dx <= 6; ++dx) {
      red += reddish(
          p.at(static_cast<int>(std::lround(x)) + dx, static_cast<int>(std::lround(y)) + dy));
    }
  }
  EXPECT_GE(red, 40);
}

TEST_F(OverlayRender, LegendHoldsTheClassesPresentOnly) {
  Frame f;
  for (int i = 0; i < kW * kH / 4; ++i) f.labels[static_cast<std::size_t>(i)] = 12;  // wall
  const Picture p = render(f);
  // The swatches are the palette's exact colours (docs/FREDSNET.md), which the blended
  // panorama never is: floor and wall are there, bookcase and sofa are not.
  EXPECT_GE(p.count({123, 255, 123}), 100);  // floor
  EXPECT_GE(p.count({50, 30, 100}), 100);    // wall
  EXPECT_EQ(p.count({255, 0, 0}), 0);        // bookcase
  EXPECT_EQ(p.count({0, 0, 255}), 0);        // sofa
}

TEST_F(OverlayRender, DepthBarFollowsTheSceneAndTheFittedScale) {
  Frame f;
  for (int i = 0; i < kW * kH; ++i)
    f.depth[static_cast<std::size_t>(i)] = 0.5f + 5.0f * i / (kW * kH - 1.0f);
  f.diagnostics.depth_scale = 1.0f;
  EXPECT_FLOAT_EQ(render(f).g.depth_lo_m, 0.0f);
  EXPECT_FLOAT_EQ(render(f).g.depth_hi_m, 6.0f);
  f.diagnostics.depth_scale = 2.0f;  // what the sectors used: the bar shows it
  EXPECT_FLOAT_EQ(render(f).g.depth_hi_m, 12.0f);
}

TEST_F(OverlayRender, AFootprintIsDrawnAndRangesBecomeClearances) {
  Frame f;
  f.scan.sectors[0] = {0.5f, SectorState::kObstacle};  // 0.5 m clearance ahead
  Footprint fp;
  fp.count = 4;
  fp.xy[0] = {0.4f, 0.3f};
  fp.xy[1] = {-0.4f, 0.3f};
  fp.xy[2] = {-0.4f, -0.3f};
  fp.xy[3] = {0.4f, -0.3f};
  OverlayInputs in = f.inputs();
  in.footprint = fp;
  Picture p;
  ASSERT_TRUE(draw_overlay(in, p.image, &p.g).is_ok());
  // The obstacle lies at 0.4 m (the front edge) + 0.5 m clearance from the centre.
  EXPECT_TRUE(p.near(0.0, 0.9, 3, reddish));
  EXPECT_FALSE(p.near(0.0, 0.5, 2, reddish));
}

TEST(OverlayInputsCheck, MissingOrEmptyInputsAreRefused) {
  if (!overlay_available()) GTEST_SKIP() << "built without cairo";
  Frame f;
  RgbImage out;
  OverlayInputs in = f.inputs();
  in.scan = nullptr;
  EXPECT_EQ(draw_overlay(in, out).code(), StatusCode::kInvalidArgument);
  SectorScan empty;
  in = f.inputs();
  in.scan = &empty;
  EXPECT_EQ(draw_overlay(in, out).code(), StatusCode::kInvalidArgument);
  in = f.inputs();
  in.outputs.depth = nullptr;
  EXPECT_EQ(draw_overlay(in, out).code(), StatusCode::kInvalidArgument);
  in = f.inputs();
  in.rgb.data = nullptr;
  EXPECT_EQ(draw_overlay(in, out).code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace panonav::app
