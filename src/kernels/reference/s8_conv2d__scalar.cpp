// SPDX-License-Identifier: Apache-2.0
// The definition of the int8 convolution: the fp32 reference's loops over integers.
#include <algorithm>
#include <cassert>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "kernels/s8_conv2d.hpp"

namespace panonav::kernels {

void s8_conv2d__scalar(const S8Conv2dParams& params, const S8Conv2dArgs& args, int row_begin,
                       int row_end) {
  const Conv2dShape& s = params.shape;
  const std::int32_t z = params.in_zero_point;
  for (int oy = row_begin; oy < row_end; ++oy) {
    for (int ox = 0; ox < s.out_w; ++ox) {
      const std::size_t opix = static_cast<std::size_t>(oy) * s.out_w + ox;
      std::int8_t* out = args.out + opix * args.out_pixel_stride;
      for (int co = 0; co < s.cout; ++co) {
        std::int64_t acc = params.bias != nullptr ? params.bias[co] : 0;
        for (int ky = 0; ky < s.kh; ++ky) {
          const int iy = conv2d_source_index(oy * s.stride - s.pad + ky, s.in_h, s.padding);
          for (int kx = 0; kx < s.kw; ++kx) {
            const int ix = conv2d_source_index(ox * s.stride - s.pad + kx, s.in_w, s.padding);
            if (iy < 0 || ix < 0) continue;  // x == z there: w * (x - z) == 0
            const std::int8_t* x =
                args.in + (static_cast<std::size_t>(iy) * s.in_w + ix) * args.in_pixel_stride;
            const std::int8_t* w =
                params.weights + ((static_cast<std::size_t>(co) * s.kh + ky) * s.kw + kx) * s.cin;
            for (int ci = 0; ci < s.cin; ++ci) acc += std::int64_t{w[ci]} * (x[ci] - z);
          }
        }
        assert(acc >= INT32_MIN && acc <= INT32_MAX);
        out[co] =
            s8_requantize(static_cast<std::int32_t>(acc), params.requant, params.activation, co);
      }
    }
  }
}

Status s8_conv2d_check_range(const S8Conv2dParams& params) {
  const Conv2dShape& s = params.shape;
  std::int64_t bias = 0;
  for (int co = 0; params.bias != nullptr && co < s.cout; ++co) {
    bias = std::max<std::int64_t>(bias, std::llabs(params.bias[co]));
  }
  const std::int64_t k = static_cast<std::int64_t>(s.kh) * s.kw * s.cin;
  if (bias + k * 128 * 255 > INT32_MAX) {
    return invalid_argument("int8 conv2d: " + std::to_string(k) +
                            " products per output and |bias| " + std::to_string(bias) +
                            " can overflow the int32 accumulator");
  }
  return Status::ok();
}

}  // namespace panonav::kernels
