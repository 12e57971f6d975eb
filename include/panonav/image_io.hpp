// SPDX-License-Identifier: Apache-2.0
// PNG and JPEG files for replaying captured frames and for writing overlays: decoded to 8-bit
// RGB, written as 8-bit RGB PNG. The format is told by the file's first bytes, never by its
// name. Load-time only: decoding allocates the image. A library built without image I/O
// (PANONAV_WITH_IMAGE_IO=OFF) answers Unsupported.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "panonav/image.hpp"
#include "panonav/status.hpp"

namespace panonav {

// False when this build has no PNG/JPEG support.
bool image_io_available();

// PNG of any bit depth and colour type and baseline or progressive JPEG become 8-bit RGB (16-bit
// samples rounded, alpha dropped, grey copied to the three channels). Images beyond 8192 x 4096
// or files beyond 256 MiB are refused before any pixel memory is allocated. Errors name the
// file: NotFound, InvalidArgument (not a regular file, too large), DataLoss (truncated or
// corrupt), ResourceExhausted, Unsupported (another format, CMYK or 12-bit JPEG).
Result<RgbImage> read_image_file(const std::string& path);
// The same for a file held in memory; `name` is used in error messages.
Result<RgbImage> decode_image(std::span<const std::uint8_t> bytes, const std::string& name);

// Writes `image` as an 8-bit RGB PNG, atomically: a failure leaves the old file or nothing,
// never part of one. `path` must not be a symlink, a folder or a device (InvalidArgument).
Status write_png(const std::string& path, ImageView image);

}  // namespace panonav
