// SPDX-License-Identifier: Apache-2.0
// AArch64 Advanced SIMD micro-kernels. The input value is loaded into lane 0 of a register and
// used by FMLA-by-element, so a broadcast costs one scalar load and no shuffle.
#include <arm_neon.h>

#include "kernels/f32_conv2d_dot_body.hpp"
#include "kernels/f32_conv2d_ukernel_body.hpp"

namespace panonav::kernels {
namespace {

struct NeonTraits {
  using V = float32x4_t;
  using B = float;
  static constexpr std::size_t kLanes = 4;
  static V zero() { return vdupq_n_f32(0.0f); }
  static V load(const float* p) { return vld1q_f32(p); }
  static V loadu(const float* p) { return vld1q_f32(p); }
  static V load_tail(const float* p, int n) {
    float t[4] = {0.0f, 0.0f, 0.0f, 0.0f};
    for (int i = 0; i < n; ++i) t[i] = p[i];
    return vld1q_f32(t);
  }
  static void storeu(float* p, V v) { vst1q_f32(p, v); }
  static void store_tail(float* p, V v, int n) {
    float t[4];
    vst1q_f32(t, v);
    for (int i = 0; i < n; ++i) p[i] = t[i];
  }
  static B bcast(const float* p) { return *p; }
  static V fmadd(B a, V b, V c) { return vfmaq_n_f32(c, b, a); }
  static V fmadd_v(V a, V b, V c) { return vfmaq_f32(c, a, b); }
  static float reduce_add(V v) { return vaddvq_f32(v); }
  static V add(V a, V b) { return vaddq_f32(a, b); }
  static V relu(V v) { return vmaxq_f32(v, vdupq_n_f32(0.0f)); }
  static V prelu(V v, V s) {
    return vbslq_f32(vcgtq_f32(v, vdupq_n_f32(0.0f)), v, vmulq_f32(v, s));
  }
};

}  // namespace

// Each pixel's input value occupies a vector register too, so m * nv accumulators + nv weight
// rows + m inputs must fit in 32: 4x16 takes 24, 8x8 takes 26 (6x16 would need 34 and spill).
void f32_conv2d_ukernel_4x16__neon(const F32Conv2dMicroArgs& p) {
  f32_conv2d_tile_dispatch<NeonTraits, 4, 4>(p);
}

void f32_conv2d_ukernel_8x8__neon(const F32Conv2dMicroArgs& p) {
  f32_conv2d_tile_dispatch<NeonTraits, 8, 2>(p);
}

void f32_conv2d_ukernel_dot_12x1__neon(const F32Conv2dMicroArgs& p) {
  f32_conv2d_dot_tile_dispatch<NeonTraits, 12, 1>(p);
}

void f32_conv2d_ukernel_dot_8x2__neon(const F32Conv2dMicroArgs& p) {
  f32_conv2d_dot_tile_dispatch<NeonTraits, 8, 2>(p);
}

void f32_conv2d_ukernel_dot_6x4__neon(const F32Conv2dMicroArgs& p) {
  f32_conv2d_dot_tile_dispatch<NeonTraits, 6, 4>(p);
}

void f32_conv2d_ukernel_dot_3x8__neon(const F32Conv2dMicroArgs& p) {
  f32_conv2d_dot_tile_dispatch<NeonTraits, 3, 8>(p);
}

}  // namespace panonav::kernels
