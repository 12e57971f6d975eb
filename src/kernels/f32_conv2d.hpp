// SPDX-License-Identifier: Apache-2.0
// fp32 2-D convolution over NHWC activations (batch 1), the one operator that carries almost all
// of FreDSNet's cost: its parameters, its per-call tensors and the scalar reference that defines
// the result. The packed fast path (f32_conv2d_packed.hpp) must agree with it to float rounding.
#pragma once

#include <cstddef>

#include "kernels/conv2d_shape.hpp"

namespace panonav::kernels {

// Weights and the fused epilogue, in the reference layout. Pointers are borrowed.
struct Conv2dParams {
  Conv2dShape shape;
  const float* weights = nullptr;  // OHWI: [cout][kh][kw][cin], contiguous
  const float* bias = nullptr;     // [cout]; nullptr means zero
  Activation activation = Activation::kNone;
  const float* prelu_slopes = nullptr;  // [cout] when activation == kPrelu
  ResidualMode residual_mode = ResidualMode::kNone;
};

// Per-call tensors. A pixel stride (in floats) larger than the channel count makes a channel
// slice of a wider tensor, so split and concat cost nothing. Row stride = width * pixel stride.
struct Conv2dArgs {
  const float* in = nullptr;
  std::size_t in_pixel_stride = 0;
  float* out = nullptr;
  std::size_t out_pixel_stride = 0;
  // If true the convolution is added to what `out` already holds (before bias-free epilogue:
  // out = epilogue(out_old + conv + bias)).
  bool accumulate = false;
  const float* residual = nullptr;  // out_h x out_w x cout view, when residual_mode != kNone
  std::size_t residual_pixel_stride = 0;
  float residual_scale = 1.0f;
};

// The reference: plain loops, obviously right. Computes output rows [row_begin, row_end).
// Per output element: acc = (accumulate ? out_old : 0) + bias + sum over (ky, kx, ci) in that
// order, then the residual/activation epilogue above.
void f32_conv2d__scalar(const Conv2dParams& params, const Conv2dArgs& args, int row_begin,
                        int row_end);

}  // namespace panonav::kernels

