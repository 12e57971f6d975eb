// SPDX-License-Identifier: Apache-2.0
// The definition of Conv2d: straightforward loops in the documented summation order, so that
// every fast variant has one obvious thing to agree with.
#include <cstddef>

#include "kernels/f32_conv2d.hpp"

namespace panonav::kernels {
namespace {

float activate(float v, Activation act, const float* slopes, int co) {
  switch (act) {
    case Activation::kNone:
      return v;
    case Activation::kRelu:
      return v > 0.0f ? v : 0.0f;
    case Activation::kPrelu:
      return v > 0.0f ? v : slopes[co] * v;
  }
  return v;
}

}  // namespace

void f32_conv2d__scalar(const Conv2dParams& params, const Conv2dArgs& args, int row_begin,
                        int row_end) {
  const Conv2dShape& s = params.shape;
  for (int oy = row_begin; oy < row_end; ++oy) {
    for (int ox = 0; ox < s.out_w; ++ox) {
      const std::size_t opix = static_cast<std::size_t>(oy) * s.out_w + ox;
      float* out = args.out + opix * args.out_pixel_stride;
      const float* res =
          args.residual != nullptr ? args.residual + opix * args.residual_pixel_stride : nullptr;
      for (int co = 0; co < s.cout; ++co) {
        float acc = args.accumulate ? out[co] : 0.0f;
        acc += params.bias != nullptr ? params.bias[co] : 0.0f;
        for (int ky = 0; ky < s.kh; ++ky) {
          const int iy = conv2d_source_index(oy * s.stride - s.pad + ky, s.in_h, s.padding);
          for (int kx = 0; kx < s.kw; ++kx) {
            const int ix = conv2d_source_index(ox * s.stride - s.pad + kx, s.in_w, s.padding);
            if (iy < 0 || ix < 0) continue;  // zero padding contributes nothing
            const float* x =
                args.in + (static_cast<std::size_t>(iy) * s.in_w + ix) * args.in_pixel_stride;
            const float* w =
                params.weights + ((static_cast<std::size_t>(co) * s.kh + ky) * s.kw + kx) * s.cin;
            for (int ci = 0; ci < s.cin; ++ci) acc += w[ci] * x[ci];
          }
        }
        float v = acc;
        if (params.residual_mode == ResidualMode::kBeforeActivation) {
          v += args.residual_scale * res[co];
        }
        v = activate(v, params.activation, params.prelu_slopes, co);
        if (params.residual_mode == ResidualMode::kAfterActivation) {
          v += args.residual_scale * res[co];
        }
        out[co] = v;
      }
    }
  }
}

}  // namespace panonav::kernels
