// SPDX-License-Identifier: Apache-2.0
// AVX-512 VNNI int8 micro-kernels (compiled with -mavx512f -mavx512bw -mavx512vl
// -mavx512vnni; run only where dispatch found all four). vpdpbusd multiplies unsigned by
// signed bytes and adds four products into an int32 lane with no intermediate saturation, so
// inputs are read as x + 128 (x ^ 0x80) and packing folds -(z + 128) * sum(w) into the bias.
#include "kernels/x86/avx512_false_uninitialized.hpp"  // first: see there

#include <immintrin.h>

#include <cstring>

#include "kernels/s8_conv2d_ukernel_body.hpp"

namespace panonav::kernels {
namespace {

// round(p / 2^n), ties away from zero, per int64 lane, n in [31, 62]:
// (p + 2^(n-1) - [p < 0]) >> n with AVX-512's arithmetic 64-bit shift.
__m512i rounding_rshift(__m512i p, __m512i n) {
  const __m512i one = _mm512_set1_epi64(1);
  const __m512i half = _mm512_sllv_epi64(one, _mm512_sub_epi64(n, one));
  const __m512i q = _mm512_add_epi64(_mm512_add_epi64(p, half), _mm512_srai_epi64(p, 63));
  return _mm512_srav_epi64(q, n);
}

struct VnniTraits {
  using Acc = __m512i;
  using W = __m512i;
  using X = __m512i;
  static constexpr std::size_t kLanes = 16;
  static constexpr std::size_t kGroup = 4;
  static Acc load_bias(const std::int32_t* p) { return _mm512_loadu_si512(p); }
  static W load_w(const std::int8_t* w) { return _mm512_loadu_si512(w); }
  // Broadcast from memory (a load, no vector ALU work) and flip the sign bits in the vector
  // unit: cheaper on Zen than xor in a general register plus a register broadcast.
  static X bcast(const std::int8_t* x) {
    std::int32_t v;
    std::memcpy(&v, x, 4);
    return _mm512_xor_si512(_mm512_set1_epi32(v), _mm512_set1_epi32(static_cast<int>(0x80808080u)));
  }
  static X bcast_tail(const std::int8_t* x, int n) {
    // Fixed-size copies: a memcpy of a run-time length would be a library call per pixel.
    std::uint32_t v = static_cast<std::uint8_t>(x[0]);
    if (n > 1) v |= static_cast<std::uint32_t>(static_cast<std::uint8_t>(x[1])) << 8;
    if (n > 2) v |= static_cast<std::uint32_t>(static_cast<std::uint8_t>(x[2])) << 16;
    return _mm512_set1_epi32(static_cast<int>(v ^ 0x80808080u));  // padded bytes meet w == 0
  }
  static Acc dot(Acc acc, X x, W w) { return _mm512_dpbusd_epi32(acc, x, w); }
  static void store(std::int8_t* dst, Acc acc, const S8Conv2dMicroArgs& p, std::size_t c0,
                    std::size_t n) {
    const __mmask16 neg = _mm512_cmplt_epi32_mask(acc, _mm512_setzero_si512());
    const __m512i m = _mm512_mask_blend_epi32(neg, _mm512_loadu_si512(p.multiplier + c0),
                                              _mm512_loadu_si512(p.neg_multiplier + c0));
    const __m512i sh = _mm512_mask_blend_epi32(neg, _mm512_loadu_si512(p.rshift + c0),
                                               _mm512_loadu_si512(p.neg_rshift + c0));
    const __m512i lo32 = _mm512_set1_epi64(0xffffffffLL);
    const __m512i pe = _mm512_mul_epi32(acc, m);
    const __m512i po = _mm512_mul_epi32(_mm512_srli_epi64(acc, 32), _mm512_srli_epi64(m, 32));
    const __m512i ye = rounding_rshift(pe, _mm512_and_si512(sh, lo32));
    const __m512i yo = rounding_rshift(po, _mm512_srli_epi64(sh, 32));
    // Each result fits int32 (the real factor is below 1): keep the low halves.
    __m512i y = _mm512_mask_blend_epi32(0xAAAA, ye, _mm512_slli_epi64(yo, 32));
    y = _mm512_add_epi32(y, _mm512_set1_epi32(p.zero_point));
    y = _mm512_max_epi32(y, _mm512_set1_epi32(p.qmin));
    y = _mm512_min_epi32(y, _mm512_set1_epi32(p.qmax));
    const __m128i b = _mm512_cvtepi32_epi8(y);
    _mm_mask_storeu_epi8(dst, static_cast<__mmask16>((1u << n) - 1u), b);
  }
};

}  // namespace

// Tiles measured on Zen 5 (GCC 12): 14x16 reaches 58 % of the vpdpbusd peak on a 3x3 512->512
// layer, 8x32 50 %; 5x64 and 6x64 (20-24 accumulators + 4 weight vectors) would fit the 32
// registers but GCC spills accumulators inside the reduction loop (39 %), and 16x16 runs out
// of general registers for its input pointers.
void s8_conv2d_ukernel_14x16c4__avx512vnni(const S8Conv2dMicroArgs& p) {
  s8_conv2d_tile_dispatch<VnniTraits, 14, 1>(p);
}

void s8_conv2d_ukernel_8x32c4__avx512vnni(const S8Conv2dMicroArgs& p) {
  s8_conv2d_tile_dispatch<VnniTraits, 8, 2>(p);
}

}  // namespace panonav::kernels
