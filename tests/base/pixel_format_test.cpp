// SPDX-License-Identifier: Apache-2.0
#include "panonav/pixel_format.hpp"

#include <gtest/gtest.h>

#include <initializer_list>

namespace panonav {
namespace {

TEST(PixelFormat, NamesRoundTrip) {
  for (PixelFormat f :
       {PixelFormat::kRgb24, PixelFormat::kYuyv, PixelFormat::kNv12, PixelFormat::kMjpeg}) {
    PixelFormat parsed = PixelFormat::kRgb24;
    ASSERT_TRUE(parse_pixel_format(pixel_format_name(f), &parsed)) << pixel_format_name(f);
    EXPECT_EQ(parsed, f);
  }
  PixelFormat untouched = PixelFormat::kNv12;
  EXPECT_FALSE(parse_pixel_format("YUYV", &untouched));
  EXPECT_FALSE(parse_pixel_format("", &untouched));
  EXPECT_EQ(untouched, PixelFormat::kNv12);
  EXPECT_STREQ(pixel_format_name(static_cast<PixelFormat>(99)), "unknown");
}

TEST(PixelFormat, FrameBytes) {
  EXPECT_EQ(pixel_format_frame_bytes(PixelFormat::kRgb24, 4, 3, 12), 36u);
  EXPECT_EQ(pixel_format_frame_bytes(PixelFormat::kYuyv, 4, 3, 16), 48u);
  // NV12: 3 luma rows plus 2 chroma rows (odd heights round up).
  EXPECT_EQ(pixel_format_frame_bytes(PixelFormat::kNv12, 4, 3, 4), 20u);
  EXPECT_EQ(pixel_format_frame_bytes(PixelFormat::kMjpeg, 4, 3, 0), 0u);
  EXPECT_EQ(pixel_format_frame_bytes(PixelFormat::kRgb24, 0, 3, 12), 0u);
}

}  // namespace
}  // namespace panonav
