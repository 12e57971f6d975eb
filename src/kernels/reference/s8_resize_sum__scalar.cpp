// SPDX-License-Identifier: Apache-2.0
#include <algorithm>
#include <cmath>
#include <string>

#include "kernels/s8_pointwise.hpp"
#include "kernels/s8_requant.hpp"

namespace panonav::kernels {

Status s8_resize_sum_params(ResizeMode mode, float scale_factor, int inputs, const float* in_scales,
                            const std::int32_t* in_zero_points, const float* alphas,
                            float out_scale, std::int32_t out_zero_point, S8ResizeSumParams* out) {
  if (inputs < 1 || inputs > kS8ResizeSumMaxInputs) {
    return invalid_argument("int8 resize sum: 1.." + std::to_string(kS8ResizeSumMaxInputs) +
                            " inputs, got " + std::to_string(inputs));
  }
  const double q22 = std::ldexp(1.0, 2 * kS8ResizeWeightBits);
  double real[kS8ResizeSumMaxInputs];
  double big = 0.0;
  for (int i = 0; i < inputs; ++i) {
    real[i] = static_cast<double>(alphas[i]) * static_cast<double>(in_scales[i]) /
              static_cast<double>(out_scale) / q22;
    if (!std::isfinite(real[i])) return invalid_argument("int8 resize sum: factor not finite");
    big = std::max(big, std::fabs(real[i]));
  }
  if (big == 0.0) return invalid_argument("int8 resize sum: every factor is 0");
  int e = 0;
  (void)std::frexp(big, &e);  // big = f * 2^e, f in [0.5, 1)
  const int rshift = 28 - e;  // the largest multiplier in [2^27, 2^28]
  if (rshift < 1 || rshift > kS8MaxShift) {
    return invalid_argument("int8 resize sum: factor " + std::to_string(big) +
                            " outside the representable range");
  }
  out->mode = mode;
  out->scale_factor = scale_factor;
  out->inputs = inputs;
  out->rshift = rshift;
  out->out_zero_point = out_zero_point;
  for (int i = 0; i < inputs; ++i) {
    const double v = std::floor(std::ldexp(std::fabs(real[i]), rshift) + 0.5);
    const auto m = static_cast<std::int32_t>(v);
    out->multiplier[i] = real[i] < 0 ? -m : m;
    out->in_zero_point[i] = in_zero_points[i];
  }
  return Status::ok();
}

void s8_resize_sum__scalar(const S8View* in, const S8View& out, const S8ResizeSumParams& p,
                           int row_begin, int row_end) {
  for (int y = row_begin; y < row_end; ++y) {
    S8ResizeTap ty[kS8ResizeSumMaxInputs];
    for (int i = 0; i < p.inputs; ++i) {
      ty[i] = s8_resize_tap(y, in[i].h, out.h, p.mode, p.scale_factor);
    }
    for (int x = 0; x < out.w; ++x) {
      std::int8_t* o = out.at(y, x);
      std::int64_t sum[256];
      for (int c0 = 0; c0 < out.c; c0 += 256) {
        const int cn = out.c - c0 < 256 ? out.c - c0 : 256;
        for (int c = 0; c < cn; ++c) sum[c] = 0;
        for (int i = 0; i < p.inputs; ++i) {
          const S8ResizeTap tx = s8_resize_tap(x, in[i].w, out.w, p.mode, p.scale_factor);
          const std::int8_t* v00 = in[i].at(ty[i].i0, tx.i0) + c0;
          const std::int8_t* v01 = in[i].at(ty[i].i0, tx.i1) + c0;
          const std::int8_t* v10 = in[i].at(ty[i].i1, tx.i0) + c0;
          const std::int8_t* v11 = in[i].at(ty[i].i1, tx.i1) + c0;
          const std::int32_t w00 = ty[i].w0 * tx.w0, w01 = ty[i].w0 * tx.w1;
          const std::int32_t w10 = ty[i].w1 * tx.w0, w11 = ty[i].w1 * tx.w1;
          const std::int32_t z = p.in_zero_point[i];
          const std::int64_t m = p.multiplier[i];
          for (int c = 0; c < cn; ++c) {
            const std::int32_t acc =
                w00 * (v00[c] - z) + w01 * (v01[c] - z) + w10 * (v10[c] - z) + w11 * (v11[c] - z);
            sum[c] += acc * m;
          }
        }
        for (int c = 0; c < cn; ++c) {
          std::int64_t q = s8_rounding_rshift(sum[c], p.rshift) + p.out_zero_point;
          if (q < -128) q = -128;
          if (q > 127) q = 127;
          o[c0 + c] = static_cast<std::int8_t>(q);
        }
      }
    }
  }
}

}  // namespace panonav::kernels
