// SPDX-License-Identifier: Apache-2.0
#include "vision/yuv_to_rgb.hpp"

#include <algorithm>

namespace panonav::vision {
namespace {

constexpr std::int32_t kRound = 1 << (kYuvFractionBits - 1);

inline std::uint8_t clamp_u8(std::int32_t v) {
  return static_cast<std::uint8_t>(std::clamp(v, 0, 255));
}

// The luma term is shared by the three channels; the chroma terms by the pixels of a pair.
struct Chroma {
  std::int32_t r, g, b;  // Q14, rounding constant included
};

inline Chroma chroma_terms(std::int32_t u, std::int32_t v, const YuvCoefficients& c) {
  const std::int32_t du = u - 128;
  const std::int32_t dv = v - 128;
  return {c.r_v * dv + kRound, kRound - c.g_u * du - c.g_v * dv, c.b_u * du + kRound};
}

inline void put_pixel(std::int32_t y, const Chroma& ch, const YuvCoefficients& c,
                      std::uint8_t* out) {
  const std::int32_t l = c.y_scale * (y - c.y_offset);
  out[0] = clamp_u8((l + ch.r) >> kYuvFractionBits);
  out[1] = clamp_u8((l + ch.g) >> kYuvFractionBits);
  out[2] = clamp_u8((l + ch.b) >> kYuvFractionBits);
}

}  // namespace

const char* yuv_range_name(YuvRange range) {
  switch (range) {
    case YuvRange::kLimited:
      return "limited";
    case YuvRange::kFull:
      return "full";
  }
  return "unknown";
}

YuvCoefficients yuv_coefficients(YuvRange range) {
  if (range == YuvRange::kFull) return {0, 16384, 22970, 5638, 11700, 29032};
  return {16, 19077, 26149, 6419, 13320, 33050};
}

void yuyv_row_to_rgb(const std::uint8_t* yuyv, int width, const YuvCoefficients& c,
                     std::uint8_t* rgb) {
  for (int x = 0; x < width; x += 2) {
    const Chroma ch = chroma_terms(yuyv[1], yuyv[3], c);
    put_pixel(yuyv[0], ch, c, rgb);
    put_pixel(yuyv[2], ch, c, rgb + 3);
    yuyv += 4;
    rgb += 6;
  }
}

void nv12_row_to_rgb(const std::uint8_t* y_row, const std::uint8_t* uv_row, int width,
                     const YuvCoefficients& c, std::uint8_t* rgb) {
  for (int x = 0; x < width; x += 2) {
    const Chroma ch = chroma_terms(uv_row[0], uv_row[1], c);
    put_pixel(y_row[0], ch, c, rgb);
    put_pixel(y_row[1], ch, c, rgb + 3);
    y_row += 2;
    uv_row += 2;
    rgb += 6;
  }
}

}  // namespace panonav::vision
