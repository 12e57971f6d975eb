// SPDX-License-Identifier: Apache-2.0
// Through the library's own codecs (codecs/image_file.hpp): the same libjpeg settings a camera
// stream's frames are encoded and decoded with.
#include "render/jpeg_round_trip.hpp"

#include <algorithm>
#include <span>
#include <string>

#include "codecs/image_file.hpp"

namespace panonav::scenegen {

Status jpeg_round_trip(std::vector<std::uint8_t>& rgb, int width, int height, int quality) {
  if (width <= 0 || height <= 0 ||
      rgb.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3) {
    return invalid_argument("JPEG round trip: " + std::to_string(rgb.size()) + " bytes for " +
                            std::to_string(width) + " x " + std::to_string(height) + " RGB");
  }
  if (quality < 1 || quality > 100) {
    return invalid_argument("JPEG quality " + std::to_string(quality) + " is not in 1-100");
  }
  const vision::ImageView view{rgb.data(), width, height, static_cast<std::size_t>(width) * 3};
  std::vector<std::uint8_t> jpeg;
  PANONAV_RETURN_IF_ERROR(codecs::encode_jpeg(view, quality, jpeg));
  PANONAV_ASSIGN_OR_RETURN(
      RgbImage decoded,
      codecs::decode_image(std::span<const std::uint8_t>(jpeg), "JPEG round trip"));
  if (decoded.width() != width || decoded.height() != height) {
    return internal_error("JPEG round trip: decoded " + std::to_string(decoded.width()) + " x " +
                          std::to_string(decoded.height()));
  }
  std::copy(decoded.data(), decoded.data() + rgb.size(), rgb.begin());
  return Status::ok();
}

}  // namespace panonav::scenegen
