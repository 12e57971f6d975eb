// SPDX-License-Identifier: Apache-2.0
#include "depth_png.hpp"

#include <png.h>

#include <cmath>
#include <cstdio>

namespace panonav::scenegen {

std::uint16_t encode_depth(float metres) {
  if (!std::isfinite(metres) || metres <= 0.0f) return kInvalidDepth;
  const double units = std::round(static_cast<double>(metres) * kDepthUnitsPerMetre);
  if (units >= kInvalidDepth) return kInvalidDepth;
  return static_cast<std::uint16_t>(units);
}

Status write_depth_png16(const std::string& path, const std::vector<float>& depth, int width,
                         int height) {
  if (width <= 0 || height <= 0 ||
      depth.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height)) {
    return invalid_argument("depth PNG " + path + ": size does not match the image");
  }
  std::vector<png_uint_16> units(depth.size());
  for (std::size_t i = 0; i < depth.size(); ++i) units[i] = encode_depth(depth[i]);
  // The simplified API reports errors in the image struct instead of longjmp, which is unsafe
  // across C++ frames.
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  image.width = static_cast<png_uint_32>(width);
  image.height = static_cast<png_uint_32>(height);
  image.format = PNG_FORMAT_LINEAR_Y;
  // Data sets are written in bulk: speed over the last few per cent of file size.
  image.flags = PNG_IMAGE_FLAG_FAST;
  const std::string tmp = path + ".tmp";
  if (png_image_write_to_file(&image, tmp.c_str(), 0, units.data(), 0, nullptr) == 0) {
    const std::string why = image.message;
    png_image_free(&image);
    std::remove(tmp.c_str());
    return io_error("cannot write " + path + ": " + why);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    return io_error("cannot write " + path);
  }
  return Status::ok();
}

}  // namespace panonav::scenegen
