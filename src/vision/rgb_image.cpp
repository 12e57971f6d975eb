// SPDX-License-Identifier: Apache-2.0
#include <string>
#include <utility>

#include "vision/image.hpp"

namespace panonav::vision {

Result<RgbImage> RgbImage::create(int width, int height) {
  if (width <= 0 || height <= 0) {
    return invalid_argument("RgbImage: size " + std::to_string(width) + "x" +
                            std::to_string(height) + " is not positive");
  }
  const std::size_t pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  if (pixels > kMaxPixels) {
    return resource_exhausted("RgbImage: " + std::to_string(width) + "x" + std::to_string(height) +
                              " exceeds the limit of " + std::to_string(kMaxPixels) + " pixels");
  }
  RgbImage image;
  image.buffer_ = AlignedBuffer(pixels * kRgbChannels);
  if (image.buffer_.failed()) {
    return resource_exhausted("RgbImage: out of memory for " + std::to_string(width) + "x" +
                              std::to_string(height));
  }
  image.width_ = width;
  image.height_ = height;
  return image;
}

}  // namespace panonav::vision
