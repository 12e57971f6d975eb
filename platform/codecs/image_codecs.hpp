// SPDX-License-Identifier: Apache-2.0
// The codec entry points behind image_file.hpp: one implementation with libpng / libjpeg-turbo,
// one that reports Unsupported when the build has no image I/O.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "codecs/image_file.hpp"
#include "panonav/status.hpp"
#include "vision/image.hpp"

namespace panonav::codecs::detail {

bool codecs_available();

Result<vision::RgbImage> decode_png(std::span<const std::uint8_t> bytes, const std::string& name,
                                    const ImageLimits& limits);
Result<vision::RgbImage> decode_jpeg(std::span<const std::uint8_t> bytes, const std::string& name,
                                     const ImageLimits& limits);

// True when a declared `width` x `height` is within `limits`; the decoders check it on the
// header, before allocating anything that grows with the image.
bool fits_limits(std::uint64_t width, std::uint64_t height, const ImageLimits& limits);
// InvalidArgument naming the file, the declared size and the limits.
Status too_large(const std::string& name, std::uint64_t width, std::uint64_t height,
                 const ImageLimits& limits);

// `channels` is 3 (RGB) or 1 (grey); row y starts at data + y * row_stride bytes. Written
// through base/file_io's AtomicOutputFile, which refuses a symlink and any of `inputs`.
Status encode_png_file(const std::string& path, const std::uint8_t* data, int width, int height,
                       std::size_t row_stride, int channels, std::span<const std::string> inputs);

}  // namespace panonav::codecs::detail
