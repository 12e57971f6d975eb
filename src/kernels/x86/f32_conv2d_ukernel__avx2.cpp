// SPDX-License-Identifier: Apache-2.0
// AVX2 + FMA3 micro-kernels (compiled with -mavx2 -mfma; run only where dispatch found both).
// 16 ymm registers: 12 accumulators, the weight row and a broadcast.
#include <immintrin.h>

#include "kernels/f32_conv2d_dot_body.hpp"
#include "kernels/f32_conv2d_ukernel_body.hpp"

namespace panonav::kernels {
namespace {

struct Avx2Traits {
  using V = __m256;
  using B = __m256;
  static constexpr std::size_t kLanes = 8;
  static __m256i mask(int n) {
    return _mm256_cmpgt_epi32(_mm256_set1_epi32(n), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
  }
  static V zero() { return _mm256_setzero_ps(); }
  static V load(const float* p) { return _mm256_load_ps(p); }
  static V loadu(const float* p) { return _mm256_loadu_ps(p); }
  static V load_tail(const float* p, int n) { return _mm256_maskload_ps(p, mask(n)); }
  static void storeu(float* p, V v) { _mm256_storeu_ps(p, v); }
  static void store_tail(float* p, V v, int n) { _mm256_maskstore_ps(p, mask(n), v); }
  static B bcast(const float* p) { return _mm256_broadcast_ss(p); }
  static V fmadd(B a, V b, V c) { return _mm256_fmadd_ps(a, b, c); }
  static V fmadd_v(V a, V b, V c) { return _mm256_fmadd_ps(a, b, c); }
  static float reduce_add(V v) {
    __m128 s4 = _mm_add_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1));
    s4 = _mm_add_ps(s4, _mm_movehl_ps(s4, s4));
    s4 = _mm_add_ss(s4, _mm_shuffle_ps(s4, s4, 1));
    return _mm_cvtss_f32(s4);
  }
  static V add(V a, V b) { return _mm256_add_ps(a, b); }
  static V relu(V v) { return _mm256_max_ps(v, _mm256_setzero_ps()); }
  static V prelu(V v, V s) {
    const V pos = _mm256_cmp_ps(v, _mm256_setzero_ps(), _CMP_GT_OQ);
    return _mm256_blendv_ps(_mm256_mul_ps(v, s), v, pos);
  }
};

}  // namespace

void f32_conv2d_ukernel_6x16__avx2(const F32Conv2dMicroArgs& p) {
  f32_conv2d_tile_dispatch<Avx2Traits, 6, 2>(p);
}

void f32_conv2d_ukernel_4x24__avx2(const F32Conv2dMicroArgs& p) {
  f32_conv2d_tile_dispatch<Avx2Traits, 4, 3>(p);
}

void f32_conv2d_ukernel_12x8__avx2(const F32Conv2dMicroArgs& p) {
  f32_conv2d_tile_dispatch<Avx2Traits, 12, 1>(p);
}

void f32_conv2d_ukernel_dot_8x1__avx2(const F32Conv2dMicroArgs& p) {
  f32_conv2d_dot_tile_dispatch<Avx2Traits, 8, 1>(p);
}

void f32_conv2d_ukernel_dot_4x2__avx2(const F32Conv2dMicroArgs& p) {
  f32_conv2d_dot_tile_dispatch<Avx2Traits, 4, 2>(p);
}

void f32_conv2d_ukernel_dot_3x4__avx2(const F32Conv2dMicroArgs& p) {
  f32_conv2d_dot_tile_dispatch<Avx2Traits, 3, 4>(p);
}

}  // namespace panonav::kernels
