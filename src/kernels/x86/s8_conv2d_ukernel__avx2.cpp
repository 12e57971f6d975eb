// SPDX-License-Identifier: Apache-2.0
// AVX2 int8 micro-kernels (compiled with -mavx2; run only where dispatch found AVX2). Inputs
// and weights are widened to int16 and multiplied by vpmaddwd, which adds two int16 products
// into an int32 lane: exact for every int8 pair (|sum| <= 2 * 128 * 128 = 2^15 fits int32), so
// unlike vpmaddubsw's saturating int16 sums it can never disagree with the reference.
#include <immintrin.h>

#include <cstring>

#include "kernels/s8_conv2d_ukernel_body.hpp"

namespace panonav::kernels {
namespace {

// round(p / 2^n), ties away from zero, for the four int64 lanes of p with per-lane n in
// [31, 62]: (p + 2^(n-1) - [p < 0]) >> n. AVX2 has no 64-bit arithmetic shift, so the floor
// shift runs as a logical one on p' + 2^62 (non-negative as an unsigned number, since
// |p'| < 2^62 + 2^61) and 2^(62-n) is subtracted afterwards: exact in modular arithmetic.
__m256i rounding_rshift(__m256i p, __m256i n) {
  const __m256i one = _mm256_set1_epi64x(1);
  const __m256i neg = _mm256_cmpgt_epi64(_mm256_setzero_si256(), p);
  const __m256i half = _mm256_sllv_epi64(one, _mm256_sub_epi64(n, one));
  __m256i q = _mm256_add_epi64(_mm256_add_epi64(p, half), neg);
  q = _mm256_add_epi64(q, _mm256_set1_epi64x(std::int64_t{1} << 62));
  q = _mm256_srlv_epi64(q, n);
  return _mm256_sub_epi64(q, _mm256_sllv_epi64(one, _mm256_sub_epi64(_mm256_set1_epi64x(62), n)));
}

struct Avx2Traits {
  using Acc = __m256i;
  using W = __m256i;
  using X = __m256i;
  static constexpr std::size_t kLanes = 8;
  static constexpr std::size_t kGroup = 2;
  static Acc load_bias(const std::int32_t* p) {
    return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p));
  }
  // 8 channels x 2 inputs, sign-extended to 16 int16.
  static W load_w(const std::int8_t* w) {
    return _mm256_cvtepi8_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(w)));
  }
  // Two input bytes, repeated into every int32 lane as two sign-extended int16.
  static X bcast(const std::int8_t* x) {
    std::int16_t v;
    std::memcpy(&v, x, 2);
    return _mm256_cvtepi8_epi16(_mm_set1_epi16(v));
  }
  static X bcast_tail(const std::int8_t* x, int /*n == 1*/) {
    return _mm256_cvtepi8_epi16(_mm_set1_epi16(static_cast<std::uint8_t>(*x)));
  }
  static Acc dot(Acc acc, X x, W w) { return _mm256_add_epi32(acc, _mm256_madd_epi16(x, w)); }
  static void store(std::int8_t* dst, Acc acc, const S8Conv2dMicroArgs& p, std::size_t c0,
                    std::size_t n) {
    auto ld = [c0](const std::int32_t* q) {
      return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(q + c0));
    };
    const __m256i neg = _mm256_cmpgt_epi32(_mm256_setzero_si256(), acc);
    const __m256i m = _mm256_blendv_epi8(ld(p.multiplier), ld(p.neg_multiplier), neg);
    const __m256i sh = _mm256_blendv_epi8(ld(p.rshift), ld(p.neg_rshift), neg);
    const __m256i lo32 = _mm256_set1_epi64x(0xffffffffLL);
    // Even lanes in the low halves of the 64-bit lanes, odd lanes shifted down.
    const __m256i pe = _mm256_mul_epi32(acc, m);
    const __m256i po = _mm256_mul_epi32(_mm256_srli_epi64(acc, 32), _mm256_srli_epi64(m, 32));
    const __m256i ye = rounding_rshift(pe, _mm256_and_si256(sh, lo32));
    const __m256i yo = rounding_rshift(po, _mm256_srli_epi64(sh, 32));
    // Each result fits int32 (the real factor is below 1): keep the low halves.
    __m256i y = _mm256_blend_epi32(ye, _mm256_slli_epi64(yo, 32), 0xAA);
    y = _mm256_add_epi32(y, _mm256_set1_epi32(p.zero_point));
    y = _mm256_max_epi32(y, _mm256_set1_epi32(p.qmin));
    y = _mm256_min_epi32(y, _mm256_set1_epi32(p.qmax));
    const __m128i w16 = _mm_packs_epi32(_mm256_castsi256_si128(y), _mm256_extracti128_si256(y, 1));
    const __m128i w8 = _mm_packs_epi16(w16, w16);
    if (n == kLanes) {
      _mm_storel_epi64(reinterpret_cast<__m128i*>(dst), w8);
    } else {
      alignas(16) std::int8_t t[16];
      _mm_store_si128(reinterpret_cast<__m128i*>(t), w8);
      std::memcpy(dst, t, n);
    }
  }
};

}  // namespace

// 16 ymm: 4 x 2 accumulators + 2 weight vectors + a broadcast (+ product temporaries).
void s8_conv2d_ukernel_4x16c2__avx2(const S8Conv2dMicroArgs& p) {
  s8_conv2d_tile_dispatch<Avx2Traits, 4, 2>(p);
}

void s8_conv2d_ukernel_8x8c2__avx2(const S8Conv2dMicroArgs& p) {
  s8_conv2d_tile_dispatch<Avx2Traits, 8, 1>(p);
}

}  // namespace panonav::kernels
