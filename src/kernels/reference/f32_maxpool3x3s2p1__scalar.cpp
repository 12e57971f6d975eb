// SPDX-License-Identifier: Apache-2.0
#include <limits>

#include "kernels/f32_pointwise.hpp"
#include "kernels/reference/pointwise_rows.hpp"

namespace panonav::kernels {

void f32_maxpool3x3s2p1__scalar(const F32View& in, const F32View& out, int row_begin, int row_end) {
  maxpool3x3s2p1_rows(in, out, -std::numeric_limits<float>::infinity(), row_begin, row_end);
}

}  // namespace panonav::kernels
