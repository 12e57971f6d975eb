// SPDX-License-Identifier: Apache-2.0
// PNG and JPEG files for replay and debugging: decoded to 8-bit RGB, written as 8-bit RGB or grey
// PNG. The format is told by the file's first bytes, never by its name. Load-time only: decoding
// allocates the image. Built without PANONAV_WITH_IMAGE_IO, every function here returns
// Unsupported.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "panonav/status.hpp"
#include "vision/image.hpp"

namespace panonav::codecs {

enum class ImageFormat : std::uint8_t { kUnknown, kPng, kJpeg };

// What a decoder accepts, checked on the file's header before any pixel memory is allocated, so
// that a few bytes declaring a huge image cannot take the memory or time a real one would.
struct ImageLimits {
  // 8192 x 4096 (32 Mpx, 96 MiB as RGB): an 8K equirectangular frame, 16 times the largest
  // panorama in the test data (2048 x 1024) and 256 times what the network sees (512 x 256).
  // Larger stills (some 360° cameras shoot 72 Mpx) must be downscaled before panonav reads them.
  std::uint64_t max_pixels = std::uint64_t{8192} * 4096;
  // Also per side, because row buffers grow with the width (the raw recordings' limit too).
  std::uint32_t max_side = 16384;
  // libjpeg's own working memory. Only progressive JPEG needs much: its coefficients for the
  // whole image, 6 bytes per pixel at 4:4:4, which is 192 MiB at max_pixels.
  std::uint64_t max_decoder_bytes = std::uint64_t{256} << 20;
  // Progressive JPEG scans: each is a pass over the whole image, so a small file of thousands of
  // tiny scans would take minutes. libjpeg's default progression has 10 (colour) or 6 (grey).
  int max_scans = 100;
};

// The largest image file read_image_file reads; a larger one is refused unread. At
// ImageLimits::max_pixels an 8-bit RGBA PNG stored without compression is 128 MiB and a 16-bit
// RGB one 192 MiB (only incompressible 16-bit RGBA is larger); a JPEG is far smaller.
inline constexpr std::uint64_t kMaxImageFileBytes = std::uint64_t{256} << 20;

// False when this build has no PNG/JPEG support.
bool image_io_available();

// The format whose signature `head` starts with (8 bytes are enough).
ImageFormat detect_image_format(std::span<const std::uint8_t> head);

// Reads and decodes `path`. PNG of any bit depth and colour type (grey, grey+alpha, RGB, RGBA,
// palette, interlaced or not) and baseline or progressive JPEG (grey or YCbCr) become 8-bit RGB:
// 16-bit samples are rounded to the nearest 8-bit value, alpha is dropped (not composited),
// grey is copied to all three channels. The file is opened without blocking and must be a
// regular file of at most kMaxImageFileBytes. Errors name the file: NotFound; InvalidArgument
// (a folder, FIFO or device; a file too large; a declared size beyond `limits`, or more
// progressive scans); DataLoss (truncated or corrupt, including any JPEG damage libjpeg
// notices); ResourceExhausted (a JPEG needing more than limits.max_decoder_bytes); Unsupported
// (another format, CMYK JPEG, 12-bit JPEG).
Result<vision::RgbImage> read_image_file(const std::string& path, const ImageLimits& limits = {});

// Decodes a PNG or JPEG held in memory; `name` is used in error messages.
Result<vision::RgbImage> decode_image(std::span<const std::uint8_t> bytes, const std::string& name,
                                      const ImageLimits& limits = {});

// Write `image` as an 8-bit RGB / 8-bit grey PNG, creating or replacing `path` atomically: the
// file is written under a temporary name beside it and renamed over it when complete, so a
// failure leaves the old file (or nothing), never part of one. `path` must not be a symlink
// (or a folder or device) nor one of `inputs`, the paths the command reads (InvalidArgument).
Status write_png_rgb(const std::string& path, vision::ImageView image,
                     std::span<const std::string> inputs = {});
Status write_png_gray(const std::string& path, vision::GrayView image,
                      std::span<const std::string> inputs = {});

// Encodes `image` as a baseline JPEG of `quality` (1..100) into `out` (its capacity is kept
// between calls, so a caller that reuses it allocates only when a frame is larger than any
// before). For the live view; Unsupported without image I/O.
Status encode_jpeg(vision::ImageView image, int quality, std::vector<std::uint8_t>& out);

}  // namespace panonav::codecs
