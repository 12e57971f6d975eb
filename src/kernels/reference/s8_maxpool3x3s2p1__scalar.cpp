// SPDX-License-Identifier: Apache-2.0
#include <cstdint>

#include "kernels/reference/pointwise_rows.hpp"
#include "kernels/s8_pointwise.hpp"

namespace panonav::kernels {

void s8_maxpool3x3s2p1__scalar(const S8View& in, const S8View& out, int row_begin, int row_end) {
  maxpool3x3s2p1_rows(in, out, std::int8_t{-128}, row_begin, row_end);
}

}  // namespace panonav::kernels
