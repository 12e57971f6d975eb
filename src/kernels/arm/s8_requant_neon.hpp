// SPDX-License-Identifier: Apache-2.0
// Requantisation of four int32 accumulators on AArch64 Advanced SIMD, shared by the NEON and
// dot-product micro-kernels. Internal linkage: include only from micro-kernel .cpp files.
#pragma once

#include <arm_neon.h>

#include <cstddef>
#include <cstdint>

#include "kernels/s8_conv2d_ukernel.hpp"

namespace panonav::kernels {
namespace {  // NOLINT(google-build-namespaces, cert-dcl59-cpp): per-file copies on purpose

// Lanes c0..c0+3 of the block: round(acc * m, n) with ties away from zero, as
// vrshl((p - [p < 0]), -n): srshl adds 2^(n-1) then shifts arithmetically, with the
// intermediate held exactly. Then the zero point and the clamp. Results fit int32 (the real
// factor is below 1), so the narrowing keeps every bit.
inline int32x4_t s8_requant4(int32x4_t acc, const S8Conv2dMicroArgs& p, std::size_t c0) {
  const uint32x4_t neg = vcltzq_s32(acc);
  const int32x4_t m =
      vbslq_s32(neg, vld1q_s32(p.neg_multiplier + c0), vld1q_s32(p.multiplier + c0));
  const int32x4_t n = vbslq_s32(neg, vld1q_s32(p.neg_rshift + c0), vld1q_s32(p.rshift + c0));
  int64x2_t lo = vmull_s32(vget_low_s32(acc), vget_low_s32(m));
  int64x2_t hi = vmull_high_s32(acc, m);
  lo = vaddq_s64(lo, vshrq_n_s64(lo, 63));
  hi = vaddq_s64(hi, vshrq_n_s64(hi, 63));
  lo = vrshlq_s64(lo, vnegq_s64(vmovl_s32(vget_low_s32(n))));
  hi = vrshlq_s64(hi, vnegq_s64(vmovl_high_s32(n)));
  int32x4_t y = vcombine_s32(vmovn_s64(lo), vmovn_s64(hi));
  y = vaddq_s32(y, vdupq_n_s32(p.zero_point));
  y = vmaxq_s32(y, vdupq_n_s32(p.qmin));
  return vminq_s32(y, vdupq_n_s32(p.qmax));
}

// Stores the first n (<= 8) of eight requantised lanes.
inline void s8_store8(std::int8_t* dst, int32x4_t a, int32x4_t b, std::size_t n) {
  const int8x8_t v = vqmovn_s16(vcombine_s16(vqmovn_s32(a), vqmovn_s32(b)));
  if (n == 8) {
    vst1_s8(dst, v);
    return;
  }
  std::int8_t t[8];
  vst1_s8(t, v);
  for (std::size_t i = 0; i < n; ++i) dst[i] = t[i];
}

}  // namespace
}  // namespace panonav::kernels
