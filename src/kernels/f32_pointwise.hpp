// SPDX-License-Identifier: Apache-2.0
// The cheap fp32 operators around the convolutions, each a scalar reference over a row range so
// the engine can split rows across threads. NHWC views with pixel strides, like f32_conv2d.hpp.
#pragma once

#include <cstddef>
#include <cstdint>

namespace panonav::kernels {

struct F32View {
  float* data = nullptr;
  int h = 0, w = 0, c = 0;
  std::size_t pixel_stride = 0;  // floats between neighbouring pixels
  float* at(int y, int x) const {
    return data + (static_cast<std::size_t>(y) * static_cast<std::size_t>(w) +
                   static_cast<std::size_t>(x)) *
                      pixel_stride;
  }
};

// Bilinear resampling exactly as torch.nn.functional.interpolate computes it on CPU in float.
//   kHalfPixel: align_corners=False with an explicit scale factor s: src = (dst + 0.5) / s - 0.5,
//               clamped at 0 (torch uses the given factor, not in/out, for the coordinates).
//   kAlignCorners: src = dst * (in - 1) / (out - 1).
enum class ResizeMode : std::uint8_t { kHalfPixel, kAlignCorners };

struct ResizeParams {
  ResizeMode mode = ResizeMode::kHalfPixel;
  float scale_factor = 1.0f;  // kHalfPixel only
  // out = (accumulate ? out : 0) + input_scale * resize(in) + residual_scale * residual
  bool accumulate = false;
  float input_scale = 1.0f;
  const float* residual = nullptr;  // same shape as out
  std::size_t residual_pixel_stride = 0;
  float residual_scale = 1.0f;
};

void f32_resize_bilinear__scalar(const F32View& in, const F32View& out, const ResizeParams& p,
                                 int row_begin, int row_end);

inline constexpr std::size_t kF32ResizeSumMaxInputs = 16;
// out = sum_i scales[i] * resize(in[i]) with align-corners taps, n <= 16 inputs: the same bits
// as f32_resize_bilinear__scalar into out for input 0 and accumulating for the others, in one
// pass over the output (the heads' sums of upsampled mediators).
void f32_resize_sum__scalar(const F32View* in, const float* scales, int n, const F32View& out,
                            int row_begin, int row_end);
using F32ResizeSumFn = void (*)(const F32View* in, const float* scales, int n, const F32View& out,
                                int row_begin, int row_end);
// The build of it for `isa` (x86-64 AVX-512 where this CPU runs it; else the portable one),
// identified by name for tests; f32_resize_sum_variants() lists every one this CPU can run.
struct F32ResizeSumKernel {
  const char* isa;
  F32ResizeSumFn fn;
};
const F32ResizeSumKernel& f32_resize_sum_kernel(bool avx512);
int f32_resize_sum_variants(const F32ResizeSumKernel** out);

// 3x3 max pooling, stride 2, padding 1 (padding never wins), as torch's MaxPool2d(3, 2, 1).
void f32_maxpool3x3s2p1__scalar(const F32View& in, const F32View& out, int row_begin, int row_end);

// out = a + b, element-wise over views of one shape; out may alias a or b.
void f32_add__scalar(const F32View& a, const F32View& b, const F32View& out, int row_begin,
                     int row_end);

// out = (rgb - mean) / std per channel; rgb is H x W x 3 floats in [0, 1] with a row stride.
void f32_normalize_rgb__scalar(const float* rgb, std::size_t rgb_row_stride, const float mean[3],
                               const float std[3], const F32View& out, int row_begin, int row_end);

// labels[y * w + x] = index of the first maximum over channels.
void f32_argmax_u8__scalar(const F32View& in, std::uint8_t* labels, int row_begin, int row_end);

}  // namespace panonav::kernels
