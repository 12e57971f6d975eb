// SPDX-License-Identifier: Apache-2.0
#include "kernels/f32_pointwise.hpp"
#include "kernels/reference/pointwise_rows.hpp"

namespace panonav::kernels {

void f32_add__scalar(const F32View& a, const F32View& b, const F32View& out, int row_begin,
                     int row_end) {
  binary_rows(a, b, out, row_begin, row_end, [](float va, float vb, int) { return va + vb; });
}

}  // namespace panonav::kernels
