// SPDX-License-Identifier: Apache-2.0
#include "assets/gimp_pattern.hpp"

#include <cstddef>
#include <cstring>

namespace panonav::scenegen {
namespace {

constexpr std::size_t kFixedHeader = 24;  // five u32 and the magic
constexpr std::uint32_t kMaxSide = 16384;

std::uint32_t be32(std::span<const std::uint8_t> b, std::size_t at) {
  return (std::uint32_t{b[at]} << 24) | (std::uint32_t{b[at + 1]} << 16) |
         (std::uint32_t{b[at + 2]} << 8) | std::uint32_t{b[at + 3]};
}

}  // namespace

Result<GimpPattern> decode_gimp_pattern(std::span<const std::uint8_t> bytes,
                                        const std::string& file) {
  if (bytes.size() < kFixedHeader) {
    return invalid_argument(file + ": " + std::to_string(bytes.size()) +
                            " bytes, too short for a GIMP pattern header");
  }
  const std::uint32_t header = be32(bytes, 0);
  const std::uint32_t version = be32(bytes, 4);
  const std::uint32_t width = be32(bytes, 8);
  const std::uint32_t height = be32(bytes, 12);
  const std::uint32_t depth = be32(bytes, 16);
  if (std::memcmp(bytes.data() + 20, "GPAT", 4) != 0) {
    return invalid_argument(file + ": not a GIMP pattern (no 'GPAT' magic)");
  }
  if (version != 1) {
    return invalid_argument(file + ": GIMP pattern version " + std::to_string(version) +
                            ", only version 1 is known");
  }
  if (width == 0 || height == 0 || width > kMaxSide || height > kMaxSide) {
    return invalid_argument(file + ": GIMP pattern of " + std::to_string(width) + " x " +
                            std::to_string(height) + " pixels (each side must be 1 to 16384)");
  }
  if (depth < 1 || depth > 4) {
    return invalid_argument(file + ": GIMP pattern with " + std::to_string(depth) +
                            " bytes per pixel (1 to 4 are defined)");
  }
  if (header < kFixedHeader || header > bytes.size()) {
    return invalid_argument(file + ": GIMP pattern header size " + std::to_string(header) +
                            " does not fit the file");
  }
  const std::size_t pixels = std::size_t{width} * height;
  if (bytes.size() - header < pixels * depth) {
    return data_loss(file + ": GIMP pattern truncated: " + std::to_string(bytes.size() - header) +
                     " pixel bytes of " + std::to_string(pixels * depth));
  }
  GimpPattern p;
  const char* name = reinterpret_cast<const char*>(bytes.data() + kFixedHeader);
  p.name.assign(name, strnlen(name, header - kFixedHeader));
  p.image.name = file;
  p.image.width = static_cast<int>(width);
  p.image.height = static_cast<int>(height);
  p.image.rgb.resize(pixels * 3);
  const std::uint8_t* src = bytes.data() + header;
  for (std::size_t i = 0; i < pixels; ++i, src += depth) {
    const bool grey = depth < 3;
    for (std::size_t c = 0; c < 3; ++c) p.image.rgb[i * 3 + c] = grey ? src[0] : src[c];
  }
  return p;
}

}  // namespace panonav::scenegen
