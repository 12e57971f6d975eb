// SPDX-License-Identifier: Apache-2.0
// int8 element-wise add with rescaling, for residual adds (a + b) and learned-scalar adds
// (a + alpha * b, alpha folded into b's multiplier): both inputs are rescaled onto one
// fixed-point scale by integer multipliers, added, rounded once and saturated.
#pragma once

#include <cstddef>
#include <cstdint>

namespace panonav::kernels {

struct S8View {
  std::int8_t* data = nullptr;
  int h = 0, w = 0, c = 0;
  std::size_t pixel_stride = 0;  // bytes between neighbouring pixels, >= c
  std::int8_t* at(int y, int x) const {
    return data + (static_cast<std::size_t>(y) * static_cast<std::size_t>(w) +
                   static_cast<std::size_t>(x)) *
                      pixel_stride;
  }
};

// out = clamp(out_zero_point + round((a - a_zp) * a_mult + (b - b_zp) * b_mult, rshift),
//             qmin, qmax), the sum in int64 and round() = s8_rounding_rshift (ties away from
// zero). Multipliers come from s8_add_multipliers(s_a / s_out, alpha * s_b / s_out).
struct S8AddParams {
  std::int32_t a_zero_point = 0, b_zero_point = 0;
  std::int32_t a_multiplier = 0, b_multiplier = 0;  // any sign
  int rshift = 31;                                  // in [1, 62]
  std::int32_t out_zero_point = 0;
  std::int32_t qmin = -128, qmax = 127;
};

// Rows [row_begin, row_end) of views of one shape; out may alias a or b.
void s8_add__scalar(const S8View& a, const S8View& b, const S8View& out, const S8AddParams& p,
                    int row_begin, int row_end);

}  // namespace panonav::kernels
