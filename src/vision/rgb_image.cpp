// SPDX-License-Identifier: Apache-2.0
#include <cstdlib>
#include <cstring>
#include <string>

#include "panonav/image.hpp"

namespace panonav {

namespace {
constexpr std::size_t kImageAlign = 64;  // a cache line, and the widest vector loads
}

void RgbImage::Free::operator()(std::uint8_t* p) const noexcept {
  std::free(p);
}

Result<RgbImage> RgbImage::create(int width, int height) {
  if (width <= 0 || height <= 0) {
    return invalid_argument("RgbImage: size " + std::to_string(width) + "x" +
                            std::to_string(height) + " is not positive");
  }
  // In 64 bits: on a 32-bit target width * height could wrap to a small size_t.
  const std::uint64_t pixels64 = static_cast<std::uint64_t>(width) * static_cast<std::uint64_t>(height);
  if (pixels64 > kMaxPixels) {
    return resource_exhausted("RgbImage: " + std::to_string(width) + "x" + std::to_string(height) +
                              " exceeds the limit of " + std::to_string(kMaxPixels) + " pixels");
  }
  const std::size_t bytes = static_cast<std::size_t>(pixels64) * kRgbChannels;
  const std::size_t rounded = (bytes + kImageAlign - 1) / kImageAlign * kImageAlign;
  auto* p = static_cast<std::uint8_t*>(std::aligned_alloc(kImageAlign, rounded));
  if (p == nullptr) {
    return resource_exhausted("RgbImage: out of memory for " + std::to_string(width) + "x" +
                              std::to_string(height));
  }
  std::memset(p, 0, rounded);
  RgbImage image;
  image.pixels_.reset(p);
  image.width_ = width;
  image.height_ = height;
  return image;
}

}  // namespace panonav
