// SPDX-License-Identifier: Apache-2.0
// Built only with PANONAV_WITH_IMAGE_IO=OFF: the image API still links and says why it fails.
#include <gtest/gtest.h>

#include "codecs/image_file.hpp"

namespace panonav::codecs {
namespace {

TEST(ImageIoDisabled, EveryCallIsUnsupportedAndSaysWhy) {
  EXPECT_FALSE(image_io_available());
  const std::uint8_t png_start[] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  const Result<vision::RgbImage> r = decode_image(png_start, "frame.png");
  EXPECT_EQ(r.status().code(), StatusCode::kUnsupported);
  EXPECT_NE(r.status().message().find("PANONAV_WITH_IMAGE_IO=OFF"), std::string::npos);
  const std::uint8_t px[3] = {};
  const Status w = write_png_rgb(::testing::TempDir() + "disabled.png", {px, 1, 1, 3});
  EXPECT_EQ(w.code(), StatusCode::kUnsupported);
}

}  // namespace
}  // namespace panonav::codecs
