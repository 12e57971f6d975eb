// SPDX-License-Identifier: Apache-2.0
// Texture reduction and GIMP patterns, on images made here with values worked out by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "assets/gimp_pattern.hpp"
#include "assets/texture_resample.hpp"

namespace panonav::scenegen {
namespace {

TEST(TextureResample, SmallImagesAreCopied) {
  const std::vector<std::uint8_t> rgb = {1, 2, 3, 4, 5, 6};
  const TextureImage t = downscale_texture("t", 2, 1, rgb, 2);
  EXPECT_EQ(t.width, 2);
  EXPECT_EQ(t.height, 1);
  EXPECT_EQ(t.rgb, rgb);
  EXPECT_EQ(t.name, "t");
}

TEST(TextureResample, BoxMeanInLinearLight) {
  // 4 x 2 -> 2 x 1: each output pixel is the mean of a 2 x 2 block. Black and white average to
  // linear 0.5, which is sRGB 0.7354 (code 188), not 128.
  std::vector<std::uint8_t> rgb(4 * 2 * 3, 0);
  for (int y = 0; y < 2; ++y) {
    for (int c = 0; c < 3; ++c) {
      rgb[(y * 4 + 1) * 3 + c] = 255;  // left block: one white column of two
      rgb[(y * 4 + 2) * 3 + c] = 200;  // right block: all 200
      rgb[(y * 4 + 3) * 3 + c] = 200;
    }
  }
  const TextureImage t = downscale_texture("t", 4, 2, rgb, 2);
  ASSERT_EQ(t.width, 2);
  ASSERT_EQ(t.height, 1);
  EXPECT_EQ(t.rgb[0], 188);
  EXPECT_EQ(t.rgb[3], 200);
}

TEST(TextureResample, FractionalCoverageAndAspect) {
  // 3 x 1 -> 2 x 1 (max side 2): output 0 covers source [0, 1.5): 2/3 of pixel 0 and 1/3 of
  // pixel 1. With pixel 0 white and pixel 1 black: linear 2/3, sRGB code 213.
  const std::vector<std::uint8_t> rgb = {255, 255, 255, 0, 0, 0, 0, 0, 0};
  const TextureImage t = downscale_texture("t", 3, 1, rgb, 2);
  ASSERT_EQ(t.width, 2);
  ASSERT_EQ(t.height, 1);
  EXPECT_EQ(t.rgb[0], 213);
  EXPECT_EQ(t.rgb[3], 0);
  // 1500 x 620 to at most 256: 256 x 106 (620 * 256 / 1500 = 105.8).
  const std::vector<std::uint8_t> sky(1500 * 620 * 3, 90);
  const TextureImage s = downscale_texture("sky", 1500, 620, sky, 256);
  EXPECT_EQ(s.width, 256);
  EXPECT_EQ(s.height, 106);
  EXPECT_EQ(s.rgb.size(), 256u * 106 * 3);
  EXPECT_EQ(s.rgb[1000], 90);  // a uniform image stays uniform
}

TEST(SrgbCurve, KnownPoints) {
  EXPECT_NEAR(srgb_to_linear(0.5f), 0.214041f, 1e-6);
  EXPECT_NEAR(linear_to_srgb(0.214041f), 0.5f, 1e-5);
  EXPECT_FLOAT_EQ(srgb_to_linear(0.0f), 0.0f);
  EXPECT_FLOAT_EQ(srgb_to_linear(1.0f), 1.0f);
}

std::vector<std::uint8_t> pattern(std::uint32_t header, std::uint32_t version, std::uint32_t w,
                                  std::uint32_t h, std::uint32_t depth, const std::string& name,
                                  const std::vector<std::uint8_t>& pixels,
                                  const char* magic = "GPAT") {
  std::vector<std::uint8_t> b;
  for (const std::uint32_t v : {header, version, w, h, depth}) {
    for (int s = 24; s >= 0; s -= 8) b.push_back(static_cast<std::uint8_t>(v >> s));
  }
  b.insert(b.end(), magic, magic + 4);
  b.insert(b.end(), name.begin(), name.end());
  b.push_back(0);
  b.insert(b.end(), pixels.begin(), pixels.end());
  return b;
}

TEST(GimpPattern, GreyAndRgba) {
  const std::string name = "Two";
  const std::uint32_t header = 24 + static_cast<std::uint32_t>(name.size()) + 1;
  Result<GimpPattern> g = decode_gimp_pattern(pattern(header, 1, 2, 1, 1, name, {10, 20}), "g.pat");
  ASSERT_TRUE(g.is_ok()) << g.status().to_string();
  EXPECT_EQ(g->name, "Two");
  EXPECT_EQ(g->image.width, 2);
  EXPECT_EQ(g->image.height, 1);
  EXPECT_EQ(g->image.rgb, (std::vector<std::uint8_t>{10, 10, 10, 20, 20, 20}));

  Result<GimpPattern> a =
      decode_gimp_pattern(pattern(header, 1, 1, 2, 4, name, {1, 2, 3, 4, 5, 6, 7, 8}), "a.pat");
  ASSERT_TRUE(a.is_ok());
  EXPECT_EQ(a->image.rgb, (std::vector<std::uint8_t>{1, 2, 3, 5, 6, 7}));  // alpha dropped
}

TEST(GimpPattern, MalformedFilesAreErrors) {
  const std::uint32_t h = 29;  // 24 + "Name" + NUL
  const std::vector<std::uint8_t> px(2 * 2 * 3, 0);
  struct Bad {
    std::vector<std::uint8_t> bytes;
    StatusCode code;
  };
  const Bad bad[] = {
      {{1, 2, 3}, StatusCode::kInvalidArgument},
      {pattern(h, 1, 2, 2, 3, "Name", px, "GIMP"), StatusCode::kInvalidArgument},
      {pattern(h, 2, 2, 2, 3, "Name", px), StatusCode::kInvalidArgument},
      {pattern(h, 1, 0, 2, 3, "Name", px), StatusCode::kInvalidArgument},
      {pattern(h, 1, 2, 99999, 3, "Name", px), StatusCode::kInvalidArgument},
      {pattern(h, 1, 2, 2, 5, "Name", px), StatusCode::kInvalidArgument},
      {pattern(9999, 1, 2, 2, 3, "Name", px), StatusCode::kInvalidArgument},
      {pattern(h, 1, 2, 3, 3, "Name", px), StatusCode::kDataLoss},  // 12 of 18 pixel bytes
  };
  for (const Bad& b : bad) {
    const Result<GimpPattern> r = decode_gimp_pattern(b.bytes, "bad.pat");
    ASSERT_FALSE(r.is_ok());
    EXPECT_EQ(r.status().code(), b.code) << r.status().message();
    EXPECT_NE(r.status().message().find("bad.pat"), std::string::npos);
  }
}

}  // namespace
}  // namespace panonav::scenegen
