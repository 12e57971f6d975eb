// SPDX-License-Identifier: Apache-2.0
// Portable packed micro-kernel: the fallback of every architecture, and a check that the
// driver's packing and tiling are right independently of any SIMD code.
#include "kernels/f32_conv2d_ukernel_body.hpp"

namespace panonav::kernels {
namespace {

struct ScalarTraits {
  using V = float;
  using B = float;
  static constexpr std::size_t kLanes = 1;
  static V zero() { return 0.0f; }
  static V load(const float* p) { return *p; }
  static V loadu(const float* p) { return *p; }
  static V load_tail(const float* p, int /*n*/) { return *p; }  // one lane: always full
  static void storeu(float* p, V v) { *p = v; }
  static void store_tail(float* p, V v, int /*n*/) { *p = v; }
  static B bcast(const float* p) { return *p; }
  static V fmadd(B a, V b, V c) { return a * b + c; }
  static V add(V a, V b) { return a + b; }
  static V relu(V v) { return v > 0.0f ? v : 0.0f; }
  static V prelu(V v, V s) { return v > 0.0f ? v : s * v; }
};

}  // namespace

void f32_conv2d_ukernel_4x4__scalar(const F32Conv2dMicroArgs& p) {
  f32_conv2d_tile_dispatch<ScalarTraits, 4, 4>(p);
}

}  // namespace panonav::kernels
