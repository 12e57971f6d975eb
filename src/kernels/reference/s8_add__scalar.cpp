// SPDX-License-Identifier: Apache-2.0
#include <cstdint>

#include "kernels/s8_add.hpp"
#include "kernels/s8_requant.hpp"

namespace panonav::kernels {

void s8_add__scalar(const S8View& a, const S8View& b, const S8View& out, const S8AddParams& p,
                    int row_begin, int row_end) {
  for (int y = row_begin; y < row_end; ++y) {
    for (int x = 0; x < out.w; ++x) {
      const std::int8_t* pa = a.at(y, x);
      const std::int8_t* pb = b.at(y, x);
      std::int8_t* po = out.at(y, x);
      for (int c = 0; c < out.c; ++c) {
        // Both products below 2^40 in magnitude: their sum is exact in int64.
        const std::int64_t sum = std::int64_t{pa[c] - p.a_zero_point} * p.a_multiplier +
                                 std::int64_t{pb[c] - p.b_zero_point} * p.b_multiplier;
        std::int64_t v = s8_rounding_rshift(sum, p.rshift) + p.out_zero_point;
        if (v < p.qmin) v = p.qmin;
        if (v > p.qmax) v = p.qmax;
        po[c] = static_cast<std::int8_t>(v);
      }
    }
  }
}

}  // namespace panonav::kernels
