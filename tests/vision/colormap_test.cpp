// SPDX-License-Identifier: Apache-2.0
#include "vision/colormap.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <tuple>
#include <vector>

namespace panonav::vision {
namespace {

// Typed again from docs/FREDSNET.md ("Classes and display colours").
const Rgb8 kSpecColours[14] = {{0, 0, 0},       {100, 0, 0},     {0, 0, 100},     {255, 0, 0},
                               {123, 123, 255}, {255, 123, 123}, {200, 200, 200}, {0, 100, 0},
                               {100, 220, 100}, {123, 255, 123}, {0, 0, 255},     {0, 255, 0},
                               {50, 30, 100},   {200, 200, 220}};

std::tuple<int, int, int> key(Rgb8 c) {
  return {c.r, c.g, c.b};
}

// CIE 1976 L* of an sRGB colour (D65), written independently of the palette generator (which
// works in OKLab).
double cie_lightness(Rgb8 c) {
  auto linear = [](std::uint8_t v) {
    const double s = v / 255.0;
    return s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4);
  };
  const double y = 0.2126 * linear(c.r) + 0.7152 * linear(c.g) + 0.0722 * linear(c.b);
  return y > 216.0 / 24389.0 ? 116.0 * std::cbrt(y) - 16.0 : y * 24389.0 / 27.0;
}

TEST(LabelColours, FirstFourteenAreTheAuthorsPalette) {
  ASSERT_EQ(fredsnet_palette().size(), 14u);
  for (int i = 0; i < 14; ++i) {
    EXPECT_EQ(fredsnet_palette()[i], kSpecColours[i]) << "class " << i;
    EXPECT_EQ(label_color(static_cast<std::uint8_t>(i)), kSpecColours[i]) << "class " << i;
  }
}

TEST(LabelColours, EveryLabelHasItsOwnColour) {
  std::set<std::tuple<int, int, int>> seen;
  for (int i = 0; i < 256; ++i) {
    const Rgb8 c = label_color(static_cast<std::uint8_t>(i));
    EXPECT_TRUE(seen.insert(key(c)).second) << "label " << i << " repeats a colour";
    if (i > 0) {
      EXPECT_NE(c, Rgb8{}) << "label " << i << " is black, the colour of <UNK>";
    }
  }
}

TEST(LabelColours, ExtraClassesOfASmallModelAreClearlyApart) {
  // A model with up to 32 classes: the 18 generated colours differ from each other and from the
  // authors' 14 by a clear margin, not by one step of one channel.
  for (int i = 14; i < 32; ++i) {
    for (int j = 0; j < i; ++j) {
      const Rgb8 a = label_color(static_cast<std::uint8_t>(i));
      const Rgb8 b = label_color(static_cast<std::uint8_t>(j));
      const int d = std::abs(a.r - b.r) + std::abs(a.g - b.g) + std::abs(a.b - b.b);
      EXPECT_GE(d, 90) << "labels " << i << " and " << j;
    }
  }
}

TEST(LabelColours, ColorizeWritesEachPixelThroughStrides) {
  const std::uint8_t labels[2 * 4] = {0, 9, 12, 77,  // row 0 (last is padding)
                                      4, 3, 13, 77};
  std::vector<std::uint8_t> out(2 * 10, 0xEE);
  ASSERT_TRUE(colorize_labels({labels, 3, 2, 4}, {out.data(), 3, 2, 10}).is_ok());
  const Rgb8 want[2][3] = {{kSpecColours[0], kSpecColours[9], kSpecColours[12]},
                           {kSpecColours[4], kSpecColours[3], kSpecColours[13]}};
  for (int y = 0; y < 2; ++y) {
    for (int x = 0; x < 3; ++x) {
      const std::uint8_t* p = out.data() + y * 10 + x * 3;
      EXPECT_EQ((Rgb8{p[0], p[1], p[2]}), want[y][x]);
    }
    EXPECT_EQ(out[static_cast<std::size_t>(y * 10 + 9)], 0xEE);  // padding untouched
  }
  EXPECT_EQ(colorize_labels({labels, 3, 2, 4}, {out.data(), 2, 2, 10}).code(),
            StatusCode::kInvalidArgument);
}

TEST(DepthColours, LightnessRisesFromNearToFar) {
  const auto pal = depth_palette();
  ASSERT_EQ(pal.size(), 256u);
  for (std::size_t i = 1; i < pal.size(); ++i) {
    EXPECT_GE(cie_lightness(pal[i]), cie_lightness(pal[i - 1]) - 1e-9) << "entry " << i;
  }
  EXPECT_GT(cie_lightness(pal[255]) - cie_lightness(pal[0]), 60.0);
  // Dark blue-violet near, light yellow far.
  EXPECT_GT(pal[0].b, pal[0].r);
  EXPECT_GT(pal[0].b, pal[0].g);
  EXPECT_GT(pal[255].r, pal[255].b + 100);
  EXPECT_GT(pal[255].g, pal[255].b + 100);
  for (const Rgb8& c : pal) EXPECT_NE(c, Rgb8{});  // black stays free for invalid depth
}

TEST(DepthColours, FixedRangeMapping) {
  const auto pal = depth_palette();
  EXPECT_EQ(depth_color(10.0f, 10.0f), pal[255]);
  EXPECT_EQ(depth_color(25.0f, 10.0f), pal[255]);  // beyond the range: farthest colour
  EXPECT_EQ(depth_color(1e-6f, 10.0f), pal[0]);
  EXPECT_EQ(depth_color(5.0f, 10.0f), pal[128]);  // 127.5 rounds up
  EXPECT_EQ(depth_color(1.0f, 10.0f), pal[26]);   // 25.5 rounds up
  EXPECT_EQ(depth_color(0.98f, 10.0f), pal[25]);  // 24.99
}

TEST(DepthColours, InvalidDepthIsBlack) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  for (float d : {0.0f, -0.0f, -1.0f, nan, inf, -inf}) EXPECT_EQ(depth_color(d, 10.0f), Rgb8{});
  EXPECT_EQ(depth_color(1.0f, 0.0f), Rgb8{});
  EXPECT_EQ(depth_color(1.0f, nan), Rgb8{});
}

TEST(DepthColours, ColorizeDepthImage) {
  const float depth[2 * 3] = {0.0f, 2.0f, 99.0f, 4.0f, -1.0f, 1.0f};
  std::vector<std::uint8_t> out(2 * 9);
  ASSERT_TRUE(colorize_depth({depth, 3, 2, 3}, 4.0f, {out.data(), 3, 2, 9}).is_ok());
  const auto pal = depth_palette();
  const Rgb8 want[6] = {Rgb8{}, pal[128], pal[255], pal[255], Rgb8{}, pal[64]};
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ((Rgb8{out[i * 3], out[i * 3 + 1], out[i * 3 + 2]}), want[i]) << "pixel " << i;
  }
  EXPECT_EQ(colorize_depth({depth, 3, 2, 3}, 0.0f, {out.data(), 3, 2, 9}).code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(colorize_depth({depth, 3, 2, 3}, 4.0f, {out.data(), 3, 1, 9}).code(),
            StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace panonav::vision
