// SPDX-License-Identifier: Apache-2.0
// The codec entry points behind image_file.hpp: one implementation with libpng / libjpeg-turbo,
// one that reports Unsupported when the build has no image I/O.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "panonav/status.hpp"
#include "vision/image.hpp"

namespace panonav::replay::detail {

bool codecs_available();

Result<vision::RgbImage> decode_png(std::span<const std::uint8_t> bytes, const std::string& name);
Result<vision::RgbImage> decode_jpeg(std::span<const std::uint8_t> bytes, const std::string& name);

// `channels` is 3 (RGB) or 1 (grey); row y starts at data + y * row_stride bytes.
Status encode_png_file(const std::string& path, const std::uint8_t* data, int width, int height,
                       std::size_t row_stride, int channels);

}  // namespace panonav::replay::detail
