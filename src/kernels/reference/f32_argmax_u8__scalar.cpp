// SPDX-License-Identifier: Apache-2.0
#include "kernels/f32_pointwise.hpp"

namespace panonav::kernels {

void f32_argmax_u8__scalar(const F32View& in, std::uint8_t* labels, int row_begin, int row_end) {
  for (int y = row_begin; y < row_end; ++y) {
    for (int x = 0; x < in.w; ++x) {
      const float* v = in.at(y, x);
      int best = 0;
      for (int c = 1; c < in.c; ++c) {
        if (v[c] > v[best]) best = c;  // strict: the first maximum wins, as torch.argmax
      }
      labels[static_cast<std::size_t>(y) * static_cast<std::size_t>(in.w) +
             static_cast<std::size_t>(x)] = static_cast<std::uint8_t>(best);
    }
  }
}

}  // namespace panonav::kernels
