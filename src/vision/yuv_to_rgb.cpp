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

void yuyv_row_to_planes__scalar(const std::uint8_t* yuyv, int width, const YuvCoefficients& c,
                                std::uint8_t* r, std::uint8_t* g, std::uint8_t* b) {
  std::uint8_t px[6];
  for (int x = 0; x < width; x += 2) {
    const Chroma ch = chroma_terms(yuyv[1], yuyv[3], c);
    put_pixel(yuyv[0], ch, c, px);
    put_pixel(yuyv[2], ch, c, px + 3);
    r[x] = px[0], g[x] = px[1], b[x] = px[2];
    r[x + 1] = px[3], g[x + 1] = px[4], b[x + 1] = px[5];
    yuyv += 4;
  }
}

void nv12_row_to_planes__scalar(const std::uint8_t* y_row, const std::uint8_t* uv_row, int width,
                                const YuvCoefficients& c, std::uint8_t* r, std::uint8_t* g,
                                std::uint8_t* b) {
  std::uint8_t px[6];
  for (int x = 0; x < width; x += 2) {
    const Chroma ch = chroma_terms(uv_row[x], uv_row[x + 1], c);
    put_pixel(y_row[x], ch, c, px);
    put_pixel(y_row[x + 1], ch, c, px + 3);
    r[x] = px[0], g[x] = px[1], b[x] = px[2];
    r[x + 1] = px[3], g[x + 1] = px[4], b[x + 1] = px[5];
  }
}

YuvPlanarKernels yuv_planar_kernels(const YuvCoefficients& c) {
  // The SIMD kernels multiply in int16 lanes: every coefficient must fit, b_u halved.
  const std::int32_t fits[] = {c.y_scale, c.r_v, c.g_u, c.g_v, c.b_u / 2, c.y_offset};
  bool ok = c.b_u % 2 == 0;
  for (std::int32_t v : fits) ok = ok && v >= 0 && v <= 32767;
#if defined(__x86_64__) || defined(_M_X64)
  if (ok && __builtin_cpu_supports("avx2")) {
    return {"avx2", yuyv_row_to_planes__avx2, nv12_row_to_planes__avx2};
  }
#endif
#if defined(__SSE2__)
  if (ok) return {"sse2", yuyv_row_to_planes__sse2, nv12_row_to_planes__sse2};
#endif
#if defined(__aarch64__)
  if (ok) return {"neon", yuyv_row_to_planes__neon, nv12_row_to_planes__neon};
#endif
  (void)ok;
  return {"scalar", yuyv_row_to_planes__scalar, nv12_row_to_planes__scalar};
}

}  // namespace panonav::vision
