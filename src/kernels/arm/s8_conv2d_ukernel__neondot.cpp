// SPDX-License-Identifier: Apache-2.0
// AArch64 dot-product int8 micro-kernels (compiled with +dotprod; run only where the kernel
// reports FEAT_DotProd): sdot adds four int8 x int8 products into each int32 lane, exact, so
// inputs stay signed and packing folds -z * sum(w) into the bias.
#include <arm_neon.h>

#include <cstring>

#include "kernels/arm/s8_requant_neon.hpp"
#include "kernels/s8_conv2d_ukernel_body.hpp"

namespace panonav::kernels {
namespace {

struct NeonDotTraits {
  using Acc = int32x4_t;
  using W = int8x16_t;
  using X = int8x16_t;
  static constexpr std::size_t kLanes = 4;
  static constexpr std::size_t kGroup = 4;
  static Acc load_bias(const std::int32_t* p) { return vld1q_s32(p); }
  static W load_w(const std::int8_t* w) { return vld1q_s8(w); }
  static X bcast(const std::int8_t* x) {
    std::int32_t v;
    std::memcpy(&v, x, 4);
    return vreinterpretq_s8_s32(vdupq_n_s32(v));
  }
  static X bcast_tail(const std::int8_t* x, int n) {
    // Fixed-size copies: a memcpy of a run-time length would be a library call per pixel.
    std::uint32_t v = static_cast<std::uint8_t>(x[0]);
    if (n > 1) v |= static_cast<std::uint32_t>(static_cast<std::uint8_t>(x[1])) << 8;
    if (n > 2) v |= static_cast<std::uint32_t>(static_cast<std::uint8_t>(x[2])) << 16;
    return vreinterpretq_s8_u32(vdupq_n_u32(v));
  }
  static Acc dot(Acc acc, X x, W w) { return vdotq_s32(acc, w, x); }
  static void store(std::int8_t* dst, Acc acc, const S8Conv2dMicroArgs& p, std::size_t c0,
                    std::size_t n) {
    const int32x4_t y = s8_requant4(acc, p, c0);
    const int8x8_t v = vqmovn_s16(vcombine_s16(vqmovn_s32(y), vqmovn_s32(y)));
    std::int8_t t[8];
    vst1_s8(t, v);
    for (std::size_t i = 0; i < n; ++i) dst[i] = t[i];
  }
};

}  // namespace

// 4 x 4 accumulators + 4 weight vectors + a broadcast.
void s8_conv2d_ukernel_4x16c4__neondot(const S8Conv2dMicroArgs& p) {
  s8_conv2d_tile_dispatch<NeonDotTraits, 4, 4>(p);
}

void s8_conv2d_ukernel_8x8c4__neondot(const S8Conv2dMicroArgs& p) {
  s8_conv2d_tile_dispatch<NeonDotTraits, 8, 2>(p);
}

}  // namespace panonav::kernels
