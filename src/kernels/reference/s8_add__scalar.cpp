// SPDX-License-Identifier: Apache-2.0
#include <cstdint>

#include "kernels/reference/pointwise_rows.hpp"
#include "kernels/s8_add.hpp"
#include "kernels/s8_requant.hpp"

namespace panonav::kernels {

void s8_add__scalar(const S8View& a, const S8View& b, const S8View& out, const S8AddParams& p,
                    int row_begin, int row_end) {
  binary_rows(a, b, out, row_begin, row_end, [&p](std::int8_t va, std::int8_t vb, int) {
    // Both products below 2^40 in magnitude: their sum is exact in int64.
    const std::int64_t sum = std::int64_t{va - p.a_zero_point} * p.a_multiplier +
                             std::int64_t{vb - p.b_zero_point} * p.b_multiplier;
    std::int64_t v = s8_rounding_rshift(sum, p.rshift) + p.out_zero_point;
    if (v < p.qmin) v = p.qmin;
    if (v > p.qmax) v = p.qmax;
    return static_cast<std::int8_t>(v);
  });
}

}  // namespace panonav::kernels
