// SPDX-License-Identifier: Apache-2.0
#include "kernels/s8_pointwise.hpp"

namespace panonav::kernels {

void s8_argmax_u8__scalar(const S8View& in, std::uint8_t* labels, int row_begin, int row_end) {
  for (int y = row_begin; y < row_end; ++y) {
    for (int x = 0; x < in.w; ++x) {
      const std::int8_t* v = in.at(y, x);
      int best = 0;
      for (int c = 1; c < in.c; ++c) {
        if (v[c] > v[best]) best = c;
      }
      labels[static_cast<std::size_t>(y) * static_cast<std::size_t>(in.w) +
             static_cast<std::size_t>(x)] = static_cast<std::uint8_t>(best);
    }
  }
}

}  // namespace panonav::kernels
