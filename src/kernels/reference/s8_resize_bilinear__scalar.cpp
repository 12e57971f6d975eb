// SPDX-License-Identifier: Apache-2.0
#include <cmath>

#include "kernels/resize_source_tap.hpp"
#include "kernels/s8_pointwise.hpp"
#include "kernels/s8_requant.hpp"

namespace panonav::kernels {

// The fp32 resizes' source coordinate and fraction, the fraction rounded to the weight bits.
S8ResizeTap s8_resize_tap(int dst, int in_size, int out_size, ResizeMode mode, float scale_factor) {
  const ResizeSource s = resize_source(dst, in_size, out_size, mode, scale_factor);
  S8ResizeTap t;
  t.i0 = s.i0;
  t.i1 = s.i1;
  constexpr float kOne = static_cast<float>(1 << kS8ResizeWeightBits);
  t.w1 = static_cast<std::int32_t>(std::round(s.l1 * kOne));  // l1 in [0, 1): exact in float
  t.w0 = (1 << kS8ResizeWeightBits) - t.w1;
  return t;
}

Status s8_resize_params(ResizeMode mode, float scale_factor, float in_scale,
                        std::int32_t in_zero_point, float out_scale, std::int32_t out_zero_point,
                        S8ResizeParams* out) {
  const double real = static_cast<double>(in_scale) / static_cast<double>(out_scale) /
                      std::ldexp(1.0, 2 * kS8ResizeWeightBits);
  PANONAV_ASSIGN_OR_RETURN(S8Multiplier m, s8_conv_multiplier(real));
  out->mode = mode;
  out->scale_factor = scale_factor;
  out->in_zero_point = in_zero_point;
  out->multiplier = m.multiplier;
  out->rshift = m.rshift;
  out->out_zero_point = out_zero_point;
  return Status::ok();
}

void s8_resize_bilinear__scalar(const S8View& in, const S8View& out, const S8ResizeParams& p,
                                int row_begin, int row_end) {
  for (int y = row_begin; y < row_end; ++y) {
    const S8ResizeTap ty = s8_resize_tap(y, in.h, out.h, p.mode, p.scale_factor);
    for (int x = 0; x < out.w; ++x) {
      const S8ResizeTap tx = s8_resize_tap(x, in.w, out.w, p.mode, p.scale_factor);
      const std::int8_t* v00 = in.at(ty.i0, tx.i0);
      const std::int8_t* v01 = in.at(ty.i0, tx.i1);
      const std::int8_t* v10 = in.at(ty.i1, tx.i0);
      const std::int8_t* v11 = in.at(ty.i1, tx.i1);
      const std::int32_t w00 = ty.w0 * tx.w0, w01 = ty.w0 * tx.w1;
      const std::int32_t w10 = ty.w1 * tx.w0, w11 = ty.w1 * tx.w1;
      const std::int32_t z = p.in_zero_point;
      std::int8_t* o = out.at(y, x);
      for (int c = 0; c < out.c; ++c) {
        // The weights sum to 2^22 and |q - z| <= 255: |acc| < 2^30.
        const std::int32_t acc =
            w00 * (v00[c] - z) + w01 * (v01[c] - z) + w10 * (v10[c] - z) + w11 * (v11[c] - z);
        std::int64_t q =
            s8_rounding_rshift(static_cast<std::int64_t>(acc) * p.multiplier, p.rshift) +
            p.out_zero_point;
        if (q < -128) q = -128;
        if (q > 127) q = 127;
        o[c] = static_cast<std::int8_t>(q);
      }
    }
  }
}

}  // namespace panonav::kernels
