// SPDX-License-Identifier: Apache-2.0
#include "app/self_mask_file.hpp"

#include <cmath>
#include <cstdlib>

#include "codecs/image_file.hpp"

namespace panonav::app {
namespace {

std::string size_text(int w, int h) {
  return std::to_string(w) + "x" + std::to_string(h);
}

Status check_grey(const std::string& path, const vision::ImageView& src) {
  // Grey with JPEG's chroma noise allowed: a painted colour is far beyond this.
  constexpr int kGreyTolerance = 8;
  for (int y = 0; y < src.height; ++y) {
    const std::uint8_t* row = src.row(y);
    for (int x = 0; x < src.width; ++x) {
      const int r = row[3 * x], g = row[3 * x + 1], b = row[3 * x + 2];
      if (std::abs(r - g) > kGreyTolerance || std::abs(g - b) > kGreyTolerance) {
        return invalid_argument(path + ": self mask is not grey (pixel " + std::to_string(x) + "," +
                                std::to_string(y) +
                                " has colour; `panonav mask --painted` turns a painted frame "
                                "into a mask)");
      }
    }
  }
  return Status::ok();
}

}  // namespace

Result<std::vector<std::uint8_t>> load_self_mask(const std::string& path, int width, int height) {
  if (width < 1 || height < 1) {
    return invalid_argument("self mask: map size " + size_text(width, height) + " is empty");
  }
  PANONAV_ASSIGN_OR_RETURN(vision::RgbImage image, codecs::read_image_file(path));
  const int sw = image.width(), sh = image.height();
  // Aspect ratios compared as sw / sh against width / height, cross-multiplied.
  const double aspect_error =
      std::abs(static_cast<double>(sw) * height - static_cast<double>(width) * sh) /
      (static_cast<double>(width) * sh);
  if (aspect_error > 0.01) {
    return invalid_argument(path + ": self mask is " + size_text(sw, sh) +
                            ", not the aspect ratio of the " + size_text(width, height) +
                            " maps (a mask for another camera or crop?)");
  }
  const vision::ImageView src = image.view();
  PANONAV_RETURN_IF_ERROR(check_grey(path, src));
  std::vector<std::uint8_t> mask(static_cast<std::size_t>(width) * height);
  for (int v = 0; v < height; ++v) {
    // The source pixel whose area holds this pixel's centre.
    const int sy = std::min(sh - 1, static_cast<int>((v + 0.5) * sh / height));
    const std::uint8_t* row = src.row(sy);
    for (int u = 0; u < width; ++u) {
      const int sx = std::min(sw - 1, static_cast<int>((u + 0.5) * sw / width));
      mask[static_cast<std::size_t>(v) * width + u] = row[3 * sx + 1] >= 128 ? 255 : 0;
    }
  }
  return mask;
}

Status check_self_mask_file(const std::string& path) {
  auto image = codecs::read_image_file(path);
  if (!image) return Status(image.status().code(), "self_mask_image: " + image.status().message());
  const Status grey = check_grey(path, image->view());
  if (!grey) return Status(grey.code(), "self_mask_image: " + grey.message());
  return Status::ok();
}

Status attach_self_mask(nav::FreeSpaceOptions& options, int width, int height,
                        std::vector<std::uint8_t>* storage) {
  if (options.self_mask_image.empty() || options.self_mask.data != nullptr) return Status::ok();
  auto mask = load_self_mask(options.self_mask_image, width, height);
  if (!mask) {
    return Status(mask.status().code(), "self_mask_image: " + mask.status().message());
  }
  *storage = std::move(*mask);
  options.self_mask = {storage->data(), width, height, static_cast<std::size_t>(width)};
  return Status::ok();
}

}  // namespace panonav::app
