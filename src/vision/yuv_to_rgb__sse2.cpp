// SPDX-License-Identifier: Apache-2.0
// YUV rows -> RGB planes with SSE2 (every x86-64 CPU), eight pixels per step, in the same int32
// arithmetic as the scalar reference so the bytes are identical: each channel is one or two
// _mm_madd_epi16 of (luma, chroma) int16 pairs against (coefficient, coefficient) pairs, then
// the shift, and saturating packs that clamp exactly as the reference's clamp to [0, 255].
#if defined(__SSE2__)
#include <emmintrin.h>

#include "vision/yuv_to_rgb.hpp"

namespace panonav::vision {
namespace {

struct Consts {
  __m128i y_offset, c128, round;
  __m128i ys_rv;    // (y_scale, r_v) pairs
  __m128i ys_ngu;   // (y_scale, -g_u)
  __m128i ngv_one;  // (-g_v, 1), applied to (V', round)
  __m128i ys_bu2;   // (y_scale, b_u / 2), applied to (Y', 2 U')
};

inline __m128i pair(std::int32_t lo, std::int32_t hi) {
  return _mm_set1_epi32(static_cast<std::int32_t>((static_cast<std::uint32_t>(hi) << 16) |
                                                  (static_cast<std::uint32_t>(lo) & 0xFFFF)));
}

Consts make_consts(const YuvCoefficients& c) {
  return {_mm_set1_epi16(static_cast<short>(c.y_offset)),
          _mm_set1_epi16(128),
          _mm_set1_epi32(1 << (kYuvFractionBits - 1)),
          pair(c.y_scale, c.r_v),
          pair(c.y_scale, -c.g_u),
          pair(-c.g_v, 1),
          pair(c.y_scale, c.b_u / 2)};
}

// One channel for 8 pixels: madd of (a, b) pairs, four pixels per half.
inline __m128i channel(__m128i a, __m128i b, __m128i coef, __m128i add_lo, __m128i add_hi) {
  const __m128i lo = _mm_add_epi32(_mm_madd_epi16(_mm_unpacklo_epi16(a, b), coef), add_lo);
  const __m128i hi = _mm_add_epi32(_mm_madd_epi16(_mm_unpackhi_epi16(a, b), coef), add_hi);
  return _mm_packs_epi32(_mm_srai_epi32(lo, kYuvFractionBits),
                         _mm_srai_epi32(hi, kYuvFractionBits));
}

// y: 8 luma samples, c: (U0, V0, U1, V1, U2, V2, U3, V3), all int16 in 0..255.
inline void convert8(__m128i y, __m128i c, const Consts& k, std::uint8_t* r, std::uint8_t* g,
                     std::uint8_t* b) {
  y = _mm_sub_epi16(y, k.y_offset);
  c = _mm_sub_epi16(c, k.c128);
  // Each pixel of a pair takes its pair's U and V.
  const __m128i u =
      _mm_shufflehi_epi16(_mm_shufflelo_epi16(c, _MM_SHUFFLE(2, 2, 0, 0)), _MM_SHUFFLE(2, 2, 0, 0));
  const __m128i v =
      _mm_shufflehi_epi16(_mm_shufflelo_epi16(c, _MM_SHUFFLE(3, 3, 1, 1)), _MM_SHUFFLE(3, 3, 1, 1));
  const __m128i rnd16 = _mm_set1_epi16(1 << (kYuvFractionBits - 1));
  // G's third term: (V', round) . (-g_v, 1) = round - g_v V'.
  const __m128i gv_lo = _mm_madd_epi16(_mm_unpacklo_epi16(v, rnd16), k.ngv_one);
  const __m128i gv_hi = _mm_madd_epi16(_mm_unpackhi_epi16(v, rnd16), k.ngv_one);
  const __m128i r16 = channel(y, v, k.ys_rv, k.round, k.round);
  const __m128i g16 = channel(y, u, k.ys_ngu, gv_lo, gv_hi);
  const __m128i b16 = channel(y, _mm_add_epi16(u, u), k.ys_bu2, k.round, k.round);
  _mm_storel_epi64(reinterpret_cast<__m128i*>(r), _mm_packus_epi16(r16, r16));
  _mm_storel_epi64(reinterpret_cast<__m128i*>(g), _mm_packus_epi16(g16, g16));
  _mm_storel_epi64(reinterpret_cast<__m128i*>(b), _mm_packus_epi16(b16, b16));
}

}  // namespace

void yuyv_row_to_planes__sse2(const std::uint8_t* yuyv, int width, const YuvCoefficients& c,
                              std::uint8_t* r, std::uint8_t* g, std::uint8_t* b) {
  const Consts k = make_consts(c);
  const __m128i low_bytes = _mm_set1_epi16(0x00FF);
  int x = 0;
  for (; x + 8 <= width; x += 8) {
    const __m128i s = _mm_loadu_si128(reinterpret_cast<const __m128i*>(yuyv + 2 * x));
    convert8(_mm_and_si128(s, low_bytes), _mm_srli_epi16(s, 8), k, r + x, g + x, b + x);
  }
  if (x < width) {
    yuyv_row_to_planes__scalar(yuyv + 2 * x, width - x, c, r + x, g + x, b + x);
  }
}

void nv12_row_to_planes__sse2(const std::uint8_t* y_row, const std::uint8_t* uv_row, int width,
                              const YuvCoefficients& c, std::uint8_t* r, std::uint8_t* g,
                              std::uint8_t* b) {
  const Consts k = make_consts(c);
  const __m128i zero = _mm_setzero_si128();
  int x = 0;
  for (; x + 8 <= width; x += 8) {
    const __m128i y = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(y_row + x));
    const __m128i uv = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(uv_row + x));
    convert8(_mm_unpacklo_epi8(y, zero), _mm_unpacklo_epi8(uv, zero), k, r + x, g + x, b + x);
  }
  if (x < width) {
    nv12_row_to_planes__scalar(y_row + x, uv_row + x, width - x, c, r + x, g + x, b + x);
  }
}

}  // namespace panonav::vision
#endif  // __SSE2__
