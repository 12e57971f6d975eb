// SPDX-License-Identifier: Apache-2.0
#include "vision/image.hpp"

#include <gtest/gtest.h>

#include <cstdint>

namespace panonav::vision {
namespace {

TEST(RgbImage, CreatesZeroFilledPackedImage) {
  Result<RgbImage> made = RgbImage::create(5, 3);
  ASSERT_TRUE(made.is_ok()) << made.status().to_string();
  const RgbImage& img = *made;
  EXPECT_EQ(img.width(), 5);
  EXPECT_EQ(img.height(), 3);
  EXPECT_EQ(img.row_stride(), 15u);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(img.data()) % 64, 0u);
  for (int i = 0; i < 45; ++i) EXPECT_EQ(img.data()[i], 0);
  const ImageView v = img.view();
  EXPECT_EQ(v.row(2), img.data() + 30);
}

TEST(RgbImage, RejectsBadSizes) {
  EXPECT_EQ(RgbImage::create(0, 4).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(RgbImage::create(4, -1).status().code(), StatusCode::kInvalidArgument);
  const Result<RgbImage> huge = RgbImage::create(1 << 16, 1 << 16);
  EXPECT_EQ(huge.status().code(), StatusCode::kResourceExhausted);
  EXPECT_NE(huge.status().message().find("65536x65536"), std::string::npos);
}

TEST(RgbImage, MovesWithoutCopyingPixels) {
  RgbImage a = std::move(RgbImage::create(2, 2)).value();
  a.data()[0] = 7;
  const std::uint8_t* where = a.data();
  RgbImage b = std::move(a);
  EXPECT_EQ(b.data(), where);
  EXPECT_EQ(b.data()[0], 7);
}

TEST(Views, MutableViewsConvertToConstViewsWithSameLayout) {
  std::uint8_t pixels[2 * 8] = {};
  const MutableImageView m{pixels, 2, 2, 8};
  const ImageView v = m;
  EXPECT_EQ(v.data, pixels);
  EXPECT_EQ(v.row(1), pixels + 8);
  float f[2 * 7] = {};
  const MutableFloatImageView mf{f, 2, 2, 7};
  const FloatImageView vf = mf;
  EXPECT_EQ(vf.row(1), f + 7);
  float d[6] = {};
  const MutablePlaneView<float> md{d, 2, 2, 3};
  const DepthView vd = md;
  EXPECT_EQ(vd.row(1), d + 3);
}

}  // namespace
}  // namespace panonav::vision
