// SPDX-License-Identifier: Apache-2.0
#include "vision/yuv_to_rgb.hpp"

#include <algorithm>
#include <cstring>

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

// One pixel pair's samples: both lumas and the chroma they share.
struct YuvPair {
  std::int32_t y0, y1, u, v;
};

// Every converter, interleaved or planar, YUYV or NV12: read(x) gives pair x / 2 of the row,
// write(x, px) stores its six RGB bytes, so the arithmetic above is written once.
template <typename Read, typename Write>
inline void convert_row(int width, const YuvCoefficients& c, Read read, Write write) {
  for (int x = 0; x < width; x += 2) {
    const YuvPair p = read(x);
    const Chroma ch = chroma_terms(p.u, p.v, c);
    std::uint8_t px[6];
    put_pixel(p.y0, ch, c, px);
    put_pixel(p.y1, ch, c, px + 3);
    write(x, px);
  }
}

YuvPair yuyv_pair(const std::uint8_t* yuyv, int x) {
  const std::uint8_t* q = yuyv + 2 * x;
  return {q[0], q[2], q[1], q[3]};
}

YuvPair nv12_pair(const std::uint8_t* y_row, const std::uint8_t* uv_row, int x) {
  return {y_row[x], y_row[x + 1], uv_row[x], uv_row[x + 1]};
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
  convert_row(
      width, c, [&](int x) { return yuyv_pair(yuyv, x); },
      [&](int x, const std::uint8_t* px) { std::memcpy(rgb + 3 * x, px, 6); });
}

void nv12_row_to_rgb(const std::uint8_t* y_row, const std::uint8_t* uv_row, int width,
                     const YuvCoefficients& c, std::uint8_t* rgb) {
  convert_row(
      width, c, [&](int x) { return nv12_pair(y_row, uv_row, x); },
      [&](int x, const std::uint8_t* px) { std::memcpy(rgb + 3 * x, px, 6); });
}

namespace {

struct PlanesWriter {
  std::uint8_t* r;
  std::uint8_t* g;
  std::uint8_t* b;
  void operator()(int x, const std::uint8_t* px) const {
    r[x] = px[0], g[x] = px[1], b[x] = px[2];
    r[x + 1] = px[3], g[x + 1] = px[4], b[x + 1] = px[5];
  }
};

}  // namespace

void yuyv_row_to_planes__scalar(const std::uint8_t* yuyv, int width, const YuvCoefficients& c,
                                std::uint8_t* r, std::uint8_t* g, std::uint8_t* b) {
  convert_row(
      width, c, [&](int x) { return yuyv_pair(yuyv, x); }, PlanesWriter{r, g, b});
}

void nv12_row_to_planes__scalar(const std::uint8_t* y_row, const std::uint8_t* uv_row, int width,
                                const YuvCoefficients& c, std::uint8_t* r, std::uint8_t* g,
                                std::uint8_t* b) {
  convert_row(
      width, c, [&](int x) { return nv12_pair(y_row, uv_row, x); }, PlanesWriter{r, g, b});
}

YuvPlanarKernels yuv_planar_kernels(const YuvCoefficients& c, kernels::Isa isa) {
  // The SIMD kernels multiply in int16 lanes: every coefficient must fit, b_u halved.
  const std::int32_t fits[] = {c.y_scale, c.r_v, c.g_u, c.g_v, c.b_u / 2, c.y_offset};
  bool ok = c.b_u % 2 == 0;
  for (std::int32_t v : fits) ok = ok && v >= 0 && v <= 32767;
#if defined(__x86_64__) || defined(_M_X64)
  if (ok && (isa == kernels::Isa::kAvx2 || isa == kernels::Isa::kAvx512)) {
    return {"avx2", yuyv_row_to_planes__avx2, nv12_row_to_planes__avx2};
  }
#endif
#if defined(__aarch64__)
  if (ok && isa == kernels::Isa::kNeon) {
    return {"neon", yuyv_row_to_planes__neon, nv12_row_to_planes__neon};
  }
#endif
  (void)ok;
  (void)isa;
  return {"scalar", yuyv_row_to_planes__scalar, nv12_row_to_planes__scalar};
}

YuvPlanarKernels yuv_planar_kernels(const YuvCoefficients& c) {
  return yuv_planar_kernels(c, kernels::selected_isa_or_scalar());
}

}  // namespace panonav::vision
