// SPDX-License-Identifier: Apache-2.0
#include "kernels/s8_pointwise.hpp"

namespace panonav::kernels {

void s8_maxpool3x3s2p1__scalar(const S8View& in, const S8View& out, int row_begin, int row_end) {
  for (int y = row_begin; y < row_end; ++y) {
    for (int x = 0; x < out.w; ++x) {
      std::int8_t* o = out.at(y, x);
      for (int c = 0; c < out.c; ++c) o[c] = -128;
      for (int ky = 0; ky < 3; ++ky) {
        const int iy = 2 * y - 1 + ky;
        if (iy < 0 || iy >= in.h) continue;
        for (int kx = 0; kx < 3; ++kx) {
          const int ix = 2 * x - 1 + kx;
          if (ix < 0 || ix >= in.w) continue;
          const std::int8_t* v = in.at(iy, ix);
          for (int c = 0; c < out.c; ++c) o[c] = v[c] > o[c] ? v[c] : o[c];
        }
      }
    }
  }
}

}  // namespace panonav::kernels
