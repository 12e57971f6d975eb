// SPDX-License-Identifier: Apache-2.0
// Stand-ins for builds without PANONAV_WITH_IMAGE_IO (e.g. a cross build without the target's
// libpng), so that callers link and get a clear error instead.
#include "codecs/image_codecs.hpp"

namespace panonav::codecs::detail {
namespace {

Status no_codecs(const std::string& name) {
  return unsupported(name + ": this build has no PNG/JPEG support (PANONAV_WITH_IMAGE_IO=OFF)");
}

}  // namespace

bool codecs_available() {
  return false;
}

Result<vision::RgbImage> decode_png(std::span<const std::uint8_t>, const std::string& name,
                                    const ImageLimits&) {
  return no_codecs(name);
}

Result<vision::RgbImage> decode_jpeg(std::span<const std::uint8_t>, const std::string& name,
                                     const ImageLimits&) {
  return no_codecs(name);
}

Status encode_png_file(const std::string& path, const std::uint8_t*, int, int, std::size_t, int,
                       std::span<const std::string>) {
  return no_codecs(path);
}

}  // namespace panonav::codecs::detail

namespace panonav::codecs {

Status encode_jpeg(vision::ImageView, int, std::vector<std::uint8_t>&) {
  return unsupported("encode_jpeg: this build has no PNG/JPEG support (PANONAV_WITH_IMAGE_IO=OFF)");
}

}  // namespace panonav::codecs
