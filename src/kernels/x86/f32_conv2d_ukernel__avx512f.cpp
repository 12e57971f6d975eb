// SPDX-License-Identifier: Apache-2.0
// AVX-512F micro-kernels (compiled with -mavx512f -mavx2 -mfma; run only where dispatch found
// AVX-512F). 32 zmm registers hold up to 24 accumulators plus the weight row and a broadcast
// (kChannels), or up to 24 dot-product accumulators and the operand kept in registers (kDot).
#include <immintrin.h>

#include "kernels/f32_conv2d_dot_body.hpp"
#include "kernels/f32_conv2d_ukernel_body.hpp"

namespace panonav::kernels {
namespace {

struct Avx512Traits {
  using V = __m512;
  using B = __m512;
  static constexpr std::size_t kLanes = 16;
  static __mmask16 mask(int n) { return static_cast<__mmask16>((1u << n) - 1u); }
  static V zero() { return _mm512_setzero_ps(); }
  static V load(const float* p) { return _mm512_load_ps(p); }
  static V loadu(const float* p) { return _mm512_loadu_ps(p); }
  static V load_tail(const float* p, int n) { return _mm512_maskz_loadu_ps(mask(n), p); }
  static void storeu(float* p, V v) { _mm512_storeu_ps(p, v); }
  static void store_tail(float* p, V v, int n) { _mm512_mask_storeu_ps(p, mask(n), v); }
  static B bcast(const float* p) { return _mm512_set1_ps(*p); }
  static V fmadd(B a, V b, V c) { return _mm512_fmadd_ps(a, b, c); }
  static V fmadd_v(V a, V b, V c) { return _mm512_fmadd_ps(a, b, c); }
  // Halves fold onto each other: 256, 128, 64, 32 bits apart. The maskz forms again avoid
  // GCC 12's uninitialized warnings inside the unmasked shuffles.
  static float reduce_add(V v) {
    v = _mm512_add_ps(v, _mm512_maskz_shuffle_f32x4(0xFFFF, v, v, _MM_SHUFFLE(1, 0, 3, 2)));
    v = _mm512_add_ps(v, _mm512_maskz_shuffle_f32x4(0xFFFF, v, v, _MM_SHUFFLE(2, 3, 0, 1)));
    v = _mm512_add_ps(v, _mm512_maskz_permute_ps(0xFFFF, v, _MM_SHUFFLE(1, 0, 3, 2)));
    v = _mm512_add_ps(v, _mm512_maskz_permute_ps(0xFFFF, v, _MM_SHUFFLE(2, 3, 0, 1)));
    return _mm512_cvtss_f32(v);
  }
  static V add(V a, V b) { return _mm512_add_ps(a, b); }
  // The maskz form: GCC 12 warns (maybe-uninitialized) inside the unmasked _mm512_max_ps.
  static V relu(V v) { return _mm512_maskz_max_ps(0xFFFF, v, _mm512_setzero_ps()); }
  static V prelu(V v, V s) {
    const __mmask16 pos = _mm512_cmp_ps_mask(v, _mm512_setzero_ps(), _CMP_GT_OQ);
    return _mm512_mask_blend_ps(pos, _mm512_mul_ps(v, s), v);
  }
};

}  // namespace

void f32_conv2d_ukernel_6x64__avx512f(const F32Conv2dMicroArgs& p) {
  f32_conv2d_tile_dispatch<Avx512Traits, 6, 4>(p);
}

void f32_conv2d_ukernel_8x48__avx512f(const F32Conv2dMicroArgs& p) {
  f32_conv2d_tile_dispatch<Avx512Traits, 8, 3>(p);
}

void f32_conv2d_ukernel_12x32__avx512f(const F32Conv2dMicroArgs& p) {
  f32_conv2d_tile_dispatch<Avx512Traits, 12, 2>(p);
}

void f32_conv2d_ukernel_dot_12x1__avx512f(const F32Conv2dMicroArgs& p) {
  f32_conv2d_dot_tile_dispatch<Avx512Traits, 12, 1>(p);
}

void f32_conv2d_ukernel_dot_8x2__avx512f(const F32Conv2dMicroArgs& p) {
  f32_conv2d_dot_tile_dispatch<Avx512Traits, 8, 2>(p);
}

void f32_conv2d_ukernel_dot_6x4__avx512f(const F32Conv2dMicroArgs& p) {
  f32_conv2d_dot_tile_dispatch<Avx512Traits, 6, 4>(p);
}

void f32_conv2d_ukernel_dot_3x8__avx512f(const F32Conv2dMicroArgs& p) {
  f32_conv2d_dot_tile_dispatch<Avx512Traits, 3, 8>(p);
}

}  // namespace panonav::kernels
