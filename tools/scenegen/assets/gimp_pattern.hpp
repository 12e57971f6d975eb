// SPDX-License-Identifier: Apache-2.0
// GIMP's pattern files (.pat): a big-endian header (header size, version 1, width, height,
// bytes per pixel 1-4, the magic "GPAT", a NUL-terminated UTF-8 name) and then the raw pixels,
// rows top to bottom: grey, grey + alpha, RGB or RGBA.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "panonav/status.hpp"
#include "triangle_scene.hpp"

namespace panonav::scenegen {

struct GimpPattern {
  std::string name;    // the name stored in the file ("Parque #1")
  TextureImage image;  // RGB; grey is copied to the three channels, alpha is dropped
};

// `file` names the source in messages. InvalidArgument for a malformed header (wrong magic or
// version, a zero or over-16384 side, bytes per pixel outside 1-4, a header size that does not
// fit); DataLoss when fewer pixel bytes follow than the header declares.
Result<GimpPattern> decode_gimp_pattern(std::span<const std::uint8_t> bytes,
                                        const std::string& file);

}  // namespace panonav::scenegen
