// SPDX-License-Identifier: Apache-2.0
// The int8 operators around the convolutions (docs/QUANTISATION.md, "Engine operators"): scalar
// references over a row range, like pointwise.hpp, so the engine can split rows across
// threads. Every one is exact integer arithmetic after its (float, specified) input stage, so
// the output bits do not depend on the row split.
#pragma once

#include <cstddef>
#include <cstdint>

#include <span>

#include "kernels/dispatch.hpp"
#include "kernels/f32_pointwise.hpp"
#include "kernels/s8_add.hpp"
#include "panonav/status.hpp"

namespace panonav::kernels {

// out = s8_quantize((rgb - mean) / std, scale, zero_point): the fp32 normalisation (same
// division) quantised to the input tensor's parameters.
void s8_normalize_rgb__scalar(const float* rgb, std::size_t rgb_row_stride, const float mean[3],
                              const float std[3], float scale, std::int32_t zero_point,
                              const S8View& out, int row_begin, int row_end);

// 3x3 max pooling, stride 2, padding 1 (padding never wins). Monotone, so the output has the
// input's (scale, zero point) and the result is exactly the quantised fp32 max.
void s8_maxpool3x3s2p1__scalar(const S8View& in, const S8View& out, int row_begin, int row_end);

// Bilinear resampling in integers. The source coordinate and the fraction l1 of each axis are
// computed in float exactly as f32_resize_bilinear__scalar (torch's rule); the fraction becomes
// the Q11 weight w1 = round(l1 * 2048), w0 = 2048 - w1 (so the weights sum to 2048 exactly).
//   acc = sum over the 4 taps of wy * wx * (q - in_zero_point)         (int32, |acc| < 2^31)
//   out = clamp(out_zero_point + round(acc * multiplier / 2^rshift), -128, 127)
// with (multiplier, rshift) = s8_conv_multiplier(s_in / s_out / 2^22): one rounding.
struct S8ResizeParams {
  ResizeMode mode = ResizeMode::kHalfPixel;
  float scale_factor = 1.0f;  // kHalfPixel only
  std::int32_t in_zero_point = 0;
  std::int32_t multiplier = 0;
  int rshift = 31;
  std::int32_t out_zero_point = 0;
};
inline constexpr int kS8ResizeWeightBits = 11;
Status s8_resize_params(ResizeMode mode, float scale_factor, float in_scale,
                        std::int32_t in_zero_point, float out_scale, std::int32_t out_zero_point,
                        S8ResizeParams* out);
void s8_resize_bilinear__scalar(const S8View& in, const S8View& out, const S8ResizeParams& p,
                                int row_begin, int row_end);

// One axis of the resize rule above: source indices i0, i1 and Q11 weights w0 + w1 = 2048.
struct S8ResizeTap {
  int i0, i1;
  std::int32_t w0, w1;
};
S8ResizeTap s8_resize_tap(int dst, int in_size, int out_size, ResizeMode mode, float scale_factor);

// A weighted sum of resampled tensors, requantised once: the heads' sum of upsampled
// mediators, out = sum_i alpha_i * resize(in_i), fused as the fp32 graph fuses it.
//   acc_i = as s8_resize_bilinear__scalar (Q22 weights, |acc_i| < 2^30, int32)
//   out   = clamp(out_zero_point + round(sum_i acc_i * multiplier_i, rshift), -128, 127)
// the sum in int64, one rounding (ties away from zero). multiplier_i stands for
// alpha_i * s_i / s_out / 2^22 on one common shift chosen so that the largest |multiplier| is
// in [2^27, 2^28]: every product is below 2^58, so up to 16 inputs cannot overflow.
inline constexpr int kS8ResizeSumMaxInputs = 16;
struct S8ResizeSumParams {
  ResizeMode mode = ResizeMode::kAlignCorners;
  float scale_factor = 1.0f;  // kHalfPixel only
  int inputs = 0;
  std::int32_t in_zero_point[kS8ResizeSumMaxInputs] = {};
  std::int32_t multiplier[kS8ResizeSumMaxInputs] = {};
  int rshift = 1;
  std::int32_t out_zero_point = 0;
};
// in_scales[i], alphas[i] for `inputs` inputs; fails if a factor is not finite or the shift
// would leave [1, 62].
Status s8_resize_sum_params(ResizeMode mode, float scale_factor, int inputs, const float* in_scales,
                            const std::int32_t* in_zero_points, const float* alphas,
                            float out_scale, std::int32_t out_zero_point, S8ResizeSumParams* out);
void s8_resize_sum__scalar(const S8View* in, const S8View& out, const S8ResizeSumParams& p,
                           int row_begin, int row_end);

// PReLU on a, then a residual add, both in the one rounding of s8_add:
//   t   = (a - a_zp) * (a < a_zp ? a_neg_multiplier[c] : a_multiplier) + (b - b_zp) * b_multiplier
//   out = clamp(out_zero_point + round(t, rshift), -128, 127)
// The real factors are s_a / s_out, slope[c] * s_a / s_out and s_b / s_out, all on the common
// shift of the largest (s8_prelu_add_params). FastFC's out_glo = PReLU(BN2(...)) + glo.
struct S8PreluAddParams {
  std::int32_t a_zero_point = 0, b_zero_point = 0;
  std::int32_t a_multiplier = 0, b_multiplier = 0;
  const std::int32_t* a_neg_multiplier = nullptr;  // [c]
  int rshift = 31;                                 // in [1, 62]
  std::int32_t out_zero_point = 0;
};
// Fills the multipliers (neg_multipliers: `channels` entries, caller-owned) from the scales.
Status s8_prelu_add_params(float a_scale, std::int32_t a_zp, const float* slopes, int channels,
                           float b_scale, std::int32_t b_zp, float out_scale, std::int32_t out_zp,
                           std::int32_t* neg_multipliers, S8PreluAddParams* out);
void s8_prelu_add__scalar(const S8View& a, const S8View& b, const S8View& out,
                          const S8PreluAddParams& p, int row_begin, int row_end);

// Float islands' edges: out = s8_quantize(in) and out = s8_dequantize(in).
void s8_quantize_f32__scalar(const F32View& in, float scale, std::int32_t zero_point,
                             const S8View& out, int row_begin, int row_end);
void s8_dequantize_f32__scalar(const S8View& in, float scale, std::int32_t zero_point,
                               const F32View& out, int row_begin, int row_end);

// labels[y * w + x] = index of the first maximum over channels of int8 values (the argmax of
// the real values too: one positive scale per tensor keeps the order).
void s8_argmax_u8__scalar(const S8View& in, std::uint8_t* labels, int row_begin, int row_end);

// The fast variants of the heavy operators (same bits as the references, tested), chosen by
// the start-up ISA: every tap precomputed once (s8_resize_taps), integer loops compiled with
// the ISA's flags. "scalar" is the portable build of the same loops.
using S8ResizeFn = void (*)(const S8View& in, const S8View& out, const S8ResizeParams& p,
                            const S8ResizeTap* xtaps, const S8ResizeTap* ytaps, int row_begin,
                            int row_end);
using S8ResizeSumFn = void (*)(const S8View* in, const S8View& out, const S8ResizeSumParams& p,
                               const S8ResizeTap* const* xtaps, const S8ResizeTap* const* ytaps,
                               int row_begin, int row_end);
using S8AddFn = void (*)(const S8View& a, const S8View& b, const S8View& out, const S8AddParams& p,
                         int row_begin, int row_end);
using S8PreluAddFn = void (*)(const S8View& a, const S8View& b, const S8View& out,
                              const S8PreluAddParams& p, int row_begin, int row_end);
using S8QuantizeFn = void (*)(const F32View& in, float scale, std::int32_t zero_point,
                              const S8View& out, int row_begin, int row_end);
using S8DequantizeFn = void (*)(const S8View& in, float scale, std::int32_t zero_point,
                                const F32View& out, int row_begin, int row_end);
using S8NormalizeFn = void (*)(const float* rgb, std::size_t rgb_row_stride, const float mean[3],
                               const float std[3], float scale, std::int32_t zero_point,
                               const S8View& out, int row_begin, int row_end);
using S8MaxPoolFn = void (*)(const S8View& in, const S8View& out, int row_begin, int row_end);
using S8ArgmaxFn = void (*)(const S8View& in, std::uint8_t* labels, int row_begin, int row_end);
struct S8PointwiseKernels {
  const char* isa;
  S8ResizeFn resize;
  S8ResizeSumFn resize_sum;
  S8AddFn add;
  S8PreluAddFn prelu_add;
  S8QuantizeFn quantize;
  S8DequantizeFn dequantize;
  S8NormalizeFn normalize;
  S8MaxPoolFn maxpool;
  S8ArgmaxFn argmax;
};
// The variant for `isa` (kScalar, kAvx2, kAvx512 on x86-64; others get the portable one), which
// must be usable (selected_isa()).
const S8PointwiseKernels& s8_pointwise_kernels(Isa isa);
// Every variant this CPU can run, scalar first (for tests).
std::span<const S8PointwiseKernels> s8_pointwise_variants();
// taps[d] = s8_resize_tap(d, in_size, out_size, mode, scale_factor) for d < out_size.
void s8_resize_taps(int in_size, int out_size, ResizeMode mode, float scale_factor,
                    S8ResizeTap* taps);

}  // namespace panonav::kernels
