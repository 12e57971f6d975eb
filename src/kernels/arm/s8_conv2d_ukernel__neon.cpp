// SPDX-License-Identifier: Apache-2.0
// AArch64 Advanced SIMD int8 micro-kernels for cores without the dot-product instructions
// (Cortex-A53, A72): weights widened to int16 once per load, each input byte multiplied into
// eight channels by smlal/smlal2 by element (int16 x int16 -> int32, exact).
#include <arm_neon.h>

#include "kernels/arm/s8_requant_neon.hpp"
#include "kernels/s8_conv2d_ukernel_body.hpp"

namespace panonav::kernels {
namespace {

struct NeonTraits {
  struct Acc {
    int32x4_t lo, hi;
  };
  using W = int16x8_t;
  using X = std::int16_t;
  static constexpr std::size_t kLanes = 8;
  static constexpr std::size_t kGroup = 1;
  static Acc load_bias(const std::int32_t* p) { return {vld1q_s32(p), vld1q_s32(p + 4)}; }
  static W load_w(const std::int8_t* w) { return vmovl_s8(vld1_s8(w)); }
  static X bcast(const std::int8_t* x) { return *x; }
  static X bcast_tail(const std::int8_t* x, int /*n*/) { return *x; }  // group 1: never called
  static Acc dot(Acc acc, X x, W w) {
    return {vmlal_n_s16(acc.lo, vget_low_s16(w), x), vmlal_high_n_s16(acc.hi, w, x)};
  }
  static void store(std::int8_t* dst, Acc acc, const S8Conv2dMicroArgs& p, std::size_t c0,
                    std::size_t n) {
    s8_store8(dst, s8_requant4(acc.lo, p, c0), s8_requant4(acc.hi, p, c0 + 4), n);
  }
};

}  // namespace

// 4 x 2 x 2 = 16 accumulator registers, 2 widened weight vectors.
void s8_conv2d_ukernel_4x16c1__neon(const S8Conv2dMicroArgs& p) {
  s8_conv2d_tile_dispatch<NeonTraits, 4, 2>(p);
}

}  // namespace panonav::kernels
