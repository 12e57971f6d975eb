// SPDX-License-Identifier: Apache-2.0
// YUV rows -> RGB planes with AVX2, sixteen pixels per step, in the same int32 arithmetic as the
// scalar reference so the bytes are identical: each channel is one or two _mm256_madd_epi16 of
// (luma, chroma) int16 pairs against (coefficient, coefficient) pairs, then the shift, and
// saturating packs that clamp exactly as the reference's clamp to [0, 255]. The 256-bit unpack,
// madd and pack instructions work within each 128-bit half, so each half computes eight pixels
// and one permute at the end puts the two halves' bytes side by side.
// Compiled with -mavx2; chosen by yuv_planar_kernels() only for a kernels::Isa with AVX2.
#include <immintrin.h>

#include "vision/yuv_to_rgb.hpp"

namespace panonav::vision {
namespace {

struct Consts {
  __m256i y_offset, c128, round, round16;
  __m256i ys_rv;    // (y_scale, r_v) pairs
  __m256i ys_ngu;   // (y_scale, -g_u)
  __m256i ngv_one;  // (-g_v, 1), applied to (V', round)
  __m256i ys_bu2;   // (y_scale, b_u / 2), applied to (Y', 2 U')
};

inline __m256i pair(std::int32_t lo, std::int32_t hi) {
  return _mm256_set1_epi32(static_cast<std::int32_t>((static_cast<std::uint32_t>(hi) << 16) |
                                                     (static_cast<std::uint32_t>(lo) & 0xFFFF)));
}

Consts make_consts(const YuvCoefficients& c) {
  return {_mm256_set1_epi16(static_cast<short>(c.y_offset)),
          _mm256_set1_epi16(128),
          _mm256_set1_epi32(1 << (kYuvFractionBits - 1)),
          _mm256_set1_epi16(1 << (kYuvFractionBits - 1)),
          pair(c.y_scale, c.r_v),
          pair(c.y_scale, -c.g_u),
          pair(-c.g_v, 1),
          pair(c.y_scale, c.b_u / 2)};
}

inline __m256i channel(__m256i a, __m256i b, __m256i coef, __m256i add_lo, __m256i add_hi) {
  const __m256i lo = _mm256_add_epi32(_mm256_madd_epi16(_mm256_unpacklo_epi16(a, b), coef), add_lo);
  const __m256i hi = _mm256_add_epi32(_mm256_madd_epi16(_mm256_unpackhi_epi16(a, b), coef), add_hi);
  return _mm256_packs_epi32(_mm256_srai_epi32(lo, kYuvFractionBits),
                            _mm256_srai_epi32(hi, kYuvFractionBits));
}

// Saturates 16 int16 to bytes and stores them in pixel order.
inline void store16(__m256i v16, std::uint8_t* out) {
  const __m256i bytes = _mm256_permute4x64_epi64(_mm256_packus_epi16(v16, v16), 0x08);
  _mm_storeu_si128(reinterpret_cast<__m128i*>(out), _mm256_castsi256_si128(bytes));
}

// y: 16 luma samples; c: per 128-bit half (U0, V0, ..., U3, V3) of that half's pixel pairs.
inline void convert16(__m256i y, __m256i c, const Consts& k, std::uint8_t* r, std::uint8_t* g,
                      std::uint8_t* b) {
  y = _mm256_sub_epi16(y, k.y_offset);
  c = _mm256_sub_epi16(c, k.c128);
  const __m256i u = _mm256_shufflehi_epi16(_mm256_shufflelo_epi16(c, _MM_SHUFFLE(2, 2, 0, 0)),
                                           _MM_SHUFFLE(2, 2, 0, 0));
  const __m256i v = _mm256_shufflehi_epi16(_mm256_shufflelo_epi16(c, _MM_SHUFFLE(3, 3, 1, 1)),
                                           _MM_SHUFFLE(3, 3, 1, 1));
  const __m256i gv_lo = _mm256_madd_epi16(_mm256_unpacklo_epi16(v, k.round16), k.ngv_one);
  const __m256i gv_hi = _mm256_madd_epi16(_mm256_unpackhi_epi16(v, k.round16), k.ngv_one);
  store16(channel(y, v, k.ys_rv, k.round, k.round), r);
  store16(channel(y, u, k.ys_ngu, gv_lo, gv_hi), g);
  store16(channel(y, _mm256_add_epi16(u, u), k.ys_bu2, k.round, k.round), b);
}

}  // namespace

void yuyv_row_to_planes__avx2(const std::uint8_t* yuyv, int width, const YuvCoefficients& c,
                              std::uint8_t* r, std::uint8_t* g, std::uint8_t* b) {
  const Consts k = make_consts(c);
  const __m256i low_bytes = _mm256_set1_epi16(0x00FF);
  int x = 0;
  for (; x + 16 <= width; x += 16) {
    const __m256i s = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(yuyv + 2 * x));
    convert16(_mm256_and_si256(s, low_bytes), _mm256_srli_epi16(s, 8), k, r + x, g + x, b + x);
  }
  if (x < width) yuyv_row_to_planes__scalar(yuyv + 2 * x, width - x, c, r + x, g + x, b + x);
}

void nv12_row_to_planes__avx2(const std::uint8_t* y_row, const std::uint8_t* uv_row, int width,
                              const YuvCoefficients& c, std::uint8_t* r, std::uint8_t* g,
                              std::uint8_t* b) {
  const Consts k = make_consts(c);
  int x = 0;
  for (; x + 16 <= width; x += 16) {
    const __m256i y =
        _mm256_cvtepu8_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(y_row + x)));
    const __m256i uv =
        _mm256_cvtepu8_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(uv_row + x)));
    convert16(y, uv, k, r + x, g + x, b + x);
  }
  if (x < width)
    nv12_row_to_planes__scalar(y_row + x, uv_row + x, width - x, c, r + x, g + x, b + x);
}

}  // namespace panonav::vision
