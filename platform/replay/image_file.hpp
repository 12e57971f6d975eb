// SPDX-License-Identifier: Apache-2.0
// PNG and JPEG files for replay and debugging: decoded to 8-bit RGB, written as 8-bit RGB or grey
// PNG. The format is told by the file's first bytes, never by its name. Load-time only: decoding
// allocates the image. Built without PANONAV_WITH_IMAGE_IO, every function here returns
// Unsupported.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "panonav/status.hpp"
#include "vision/image.hpp"

namespace panonav::replay {

enum class ImageFormat : std::uint8_t { kUnknown, kPng, kJpeg };

// False when this build has no PNG/JPEG support.
bool image_io_available();

// The format whose signature `head` starts with (8 bytes are enough).
ImageFormat detect_image_format(std::span<const std::uint8_t> head);

// Reads and decodes `path`. PNG of any bit depth and colour type (grey, grey+alpha, RGB, RGBA,
// palette, interlaced or not) and baseline or progressive JPEG (grey or YCbCr) become 8-bit RGB:
// 16-bit samples are rounded to the nearest 8-bit value, alpha is dropped (not composited),
// grey is copied to all three channels. Errors name the file: NotFound, DataLoss (truncated or
// corrupt), Unsupported (another format, CMYK JPEG, 12-bit JPEG).
Result<vision::RgbImage> read_image_file(const std::string& path);

// Decodes a PNG or JPEG held in memory; `name` is used in error messages.
Result<vision::RgbImage> decode_image(std::span<const std::uint8_t> bytes, const std::string& name);

// Write `image` as an 8-bit RGB / 8-bit grey PNG, creating or replacing `path`. On failure no
// partial file is left.
Status write_png_rgb(const std::string& path, vision::ImageView image);
Status write_png_gray(const std::string& path, vision::GrayView image);

}  // namespace panonav::replay
