// SPDX-License-Identifier: Apache-2.0
// The public image I/O (panonav/image_io.hpp) over the codecs, with their default limits.
#include "codecs/image_file.hpp"
#include "panonav/image_io.hpp"

namespace panonav {

bool image_io_available() {
  return codecs::image_io_available();
}

Result<RgbImage> read_image_file(const std::string& path) {
  return codecs::read_image_file(path);
}

Result<RgbImage> decode_image(std::span<const std::uint8_t> bytes, const std::string& name) {
  return codecs::decode_image(bytes, name);
}

Status write_png(const std::string& path, ImageView image) {
  return codecs::write_png_rgb(path, image);
}

}  // namespace panonav
