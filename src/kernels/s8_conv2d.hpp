// SPDX-License-Identifier: Apache-2.0
// int8 2-D convolution over NHWC activations (batch 1): int8 weights (symmetric, per output
// channel), int8 activations with a per-tensor zero point, int32 bias and accumulators, and
// the requantisation of s8_requant.hpp with ReLU or PReLU fused. The scalar reference defines
// the result; the packed variants (s8_conv2d_packed.hpp) must match it bit for bit.
#pragma once

#include <cstddef>
#include <cstdint>

#include "kernels/conv2d_shape.hpp"
#include "kernels/s8_requant.hpp"

namespace panonav::kernels {

// Weights and the fused epilogue, in the reference layout. Pointers are borrowed.
struct S8Conv2dParams {
  Conv2dShape shape;                     // as for fp32; padding kZero or kCircular
  const std::int8_t* weights = nullptr;  // OHWI: [cout][kh][kw][cin]
  const std::int32_t* bias = nullptr;    // [cout] at scale s_in * s_w[c]; nullptr means zero
  std::int32_t in_zero_point = 0;        // of the input tensor, in [-128, 127]
  Activation activation = Activation::kNone;
  S8Requant requant;  // neg_* arrays required for kPrelu
};

// Per-call tensors; pixel strides in bytes (= elements), at least the channel counts, so
// channel slices of wider tensors work as in fp32.
struct S8Conv2dArgs {
  const std::int8_t* in = nullptr;
  std::size_t in_pixel_stride = 0;
  std::int8_t* out = nullptr;
  std::size_t out_pixel_stride = 0;
};

// The reference: plain loops. Computes output rows [row_begin, row_end). Per output element
//   acc = bias[c] + sum over (ky, kx, ci) of w * (x - in_zero_point)
// where a zero-padding position has x = in_zero_point (the real value 0, so it adds nothing)
// and circular padding wraps both axes like f32_conv2d__scalar; then s8_requantize. The sum
// must fit in int32 (s8_conv2d_check_range); it is formed in int64 here and asserted.
void s8_conv2d__scalar(const S8Conv2dParams& params, const S8Conv2dArgs& args, int row_begin,
                       int row_end);

// Whether every accumulator of this layer provably fits in int32 for every input:
// max|bias| + kh * kw * cin * 128 * 255 <= 2^31 - 1 (|w| <= 128, |x - z| <= 255).
Status s8_conv2d_check_range(const S8Conv2dParams& params);

}  // namespace panonav::kernels
