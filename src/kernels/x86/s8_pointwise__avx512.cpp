// SPDX-License-Identifier: Apache-2.0
// The int8 pointwise loops of s8_pointwise_body.hpp compiled for AVX-512 (F, BW, VL, DQ), and
// hand-written AVX-512 loops where the compiler's vectorisation of the body is poor (integer
// only: the taps come precomputed, so no float is computed here and the bits equal the
// references').
// GCC 12's AVX-512 intrinsics start their results from _mm512_undefined_*(), which it then
// reports as used uninitialized once inlined; the warning is false, so it is off in this file.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include <immintrin.h>

#include "kernels/s8_pointwise_body.hpp"

namespace panonav::kernels {
namespace {

// Channel mask of the block of 16 starting at c0.
inline __mmask16 block_mask(int c, int c0) {
  return c - c0 >= 16 ? __mmask16{0xFFFF} : static_cast<__mmask16>((1u << (c - c0)) - 1u);
}

}  // namespace

void s8_resize__avx512(const S8View& in, const S8View& out, const S8ResizeParams& p,
                       const S8ResizeTap* xt, const S8ResizeTap* yt, int rb, int re) {
  body_resize_rows(in, out, p, xt, yt, rb, re);
}
// The reference's rule, rearranged without changing a bit: the four Q11 x Q11 weights of a tap
// always sum to exactly 2^22, so sum_i m_i * acc_i equals sum_i m_i * (sum w * q) minus the
// constant sum_i m_i * z_i * 2^22, which is added once per output (int64) instead of
// subtracting z from every loaded byte. sum w * q stays within int32 (|q| <= 128:
// |sum| <= 2^29), the products m_i * acc are exact int64 (vpmuldq on the even and odd lanes
// separately), the rounding is the biased form of s8_rounding_rshift and the clamp happens in
// int64 before the narrowing, as in the reference.
void s8_resize_sum__avx512(const S8View* in, const S8View& out, const S8ResizeSumParams& p,
                           const S8ResizeTap* const* xt, const S8ResizeTap* const* yt, int rb,
                           int re) {
  const int n = p.inputs;
  std::int64_t zero_term = 0;
  for (int i = 0; i < n; ++i) {
    zero_term -= static_cast<std::int64_t>(p.multiplier[i]) * p.in_zero_point[i] *
                 (std::int64_t{1} << (2 * kS8ResizeWeightBits));
  }
  const __m512i half = _mm512_set1_epi64(std::int64_t{1} << (p.rshift - 1));
  const __m512i base = _mm512_set1_epi64(zero_term);
  const __m512i one = _mm512_set1_epi64(1);
  const __m128i shift = _mm_cvtsi32_si128(p.rshift);
  const __m512i zo = _mm512_set1_epi64(p.out_zero_point);
  const __m512i lo = _mm512_set1_epi64(-128), hi = _mm512_set1_epi64(127);
  __m512i mult[kS8ResizeSumMaxInputs];
  for (int i = 0; i < n; ++i) mult[i] = _mm512_set1_epi64(p.multiplier[i]);
  const int c = out.c;
  for (int y = rb; y < re; ++y) {
    const std::int8_t* row0[kS8ResizeSumMaxInputs];
    const std::int8_t* row1[kS8ResizeSumMaxInputs];
    std::int32_t wy0[kS8ResizeSumMaxInputs], wy1[kS8ResizeSumMaxInputs];
    for (int i = 0; i < n; ++i) {
      const S8ResizeTap ty = yt[i][y];
      row0[i] = in[i].at(ty.i0, 0);
      row1[i] = in[i].at(ty.i1, 0);
      wy0[i] = ty.w0;
      wy1[i] = ty.w1;
    }
    for (int x = 0; x < out.w; ++x) {
      std::int8_t* o = out.at(y, x);
      for (int c0 = 0; c0 < c; c0 += 16) {
        const __mmask16 m = block_mask(c, c0);
        __m512i even = base, odd = base;
        for (int i = 0; i < n; ++i) {
          const S8ResizeTap tx = xt[i][x];
          const std::size_t s = in[i].pixel_stride;
          const std::size_t x0 = static_cast<std::size_t>(tx.i0) * s + c0;
          const std::size_t x1 = static_cast<std::size_t>(tx.i1) * s + c0;
          const __m512i q00 = _mm512_cvtepi8_epi32(_mm_maskz_loadu_epi8(m, row0[i] + x0));
          const __m512i q01 = _mm512_cvtepi8_epi32(_mm_maskz_loadu_epi8(m, row0[i] + x1));
          const __m512i q10 = _mm512_cvtepi8_epi32(_mm_maskz_loadu_epi8(m, row1[i] + x0));
          const __m512i q11 = _mm512_cvtepi8_epi32(_mm_maskz_loadu_epi8(m, row1[i] + x1));
          __m512i acc = _mm512_mullo_epi32(q00, _mm512_set1_epi32(wy0[i] * tx.w0));
          acc = _mm512_add_epi32(acc, _mm512_mullo_epi32(q01, _mm512_set1_epi32(wy0[i] * tx.w1)));
          acc = _mm512_add_epi32(acc, _mm512_mullo_epi32(q10, _mm512_set1_epi32(wy1[i] * tx.w0)));
          acc = _mm512_add_epi32(acc, _mm512_mullo_epi32(q11, _mm512_set1_epi32(wy1[i] * tx.w1)));
          even = _mm512_add_epi64(even, _mm512_mul_epi32(acc, mult[i]));
          odd = _mm512_add_epi64(odd, _mm512_mul_epi32(_mm512_srli_epi64(acc, 32), mult[i]));
        }
        auto finish = [&](__m512i t) {
          const __mmask8 neg = _mm512_cmplt_epi64_mask(t, _mm512_setzero_si512());
          t = _mm512_mask_sub_epi64(_mm512_add_epi64(t, half), neg, _mm512_add_epi64(t, half), one);
          t = _mm512_add_epi64(_mm512_sra_epi64(t, shift), zo);
          return _mm512_min_epi64(_mm512_max_epi64(t, lo), hi);
        };
        const __m512i r = _mm512_mask_blend_epi32(__mmask16{0xAAAA}, finish(even),
                                                  _mm512_slli_epi64(finish(odd), 32));
        _mm_mask_storeu_epi8(o + c0, m, _mm512_cvtepi32_epi8(r));
      }
    }
  }
}
void s8_add__avx512(const S8View& a, const S8View& b, const S8View& out, const S8AddParams& p,
                    int rb, int re) {
  body_add_rows(a, b, out, p, rb, re);
}
void s8_prelu_add__avx512(const S8View& a, const S8View& b, const S8View& out,
                          const S8PreluAddParams& p, int rb, int re) {
  body_prelu_add_rows(a, b, out, p, rb, re);
}

}  // namespace panonav::kernels
