// SPDX-License-Identifier: Apache-2.0
#include "kernels/pointwise.hpp"

namespace panonav::kernels {

void f32_add__scalar(const F32View& a, const F32View& b, const F32View& out, int row_begin,
                     int row_end) {
  for (int y = row_begin; y < row_end; ++y) {
    for (int x = 0; x < out.w; ++x) {
      const float* pa = a.at(y, x);
      const float* pb = b.at(y, x);
      float* po = out.at(y, x);
      for (int c = 0; c < out.c; ++c) po[c] = pa[c] + pb[c];
    }
  }
}

}  // namespace panonav::kernels
