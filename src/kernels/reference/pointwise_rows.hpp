// SPDX-License-Identifier: Apache-2.0
// The loops that the fp32 and int8 pointwise references share (F32View or S8View, any pixel
// strides), so that each reference states only its per-element arithmetic and the two types
// cannot drift apart in how they walk a view.
#pragma once

namespace panonav::kernels {

// out(y, x, c) = op(a(y, x, c), b(y, x, c), c) for rows [row_begin, row_end).
template <typename View, typename Op>
void binary_rows(const View& a, const View& b, const View& out, int row_begin, int row_end,
                 Op&& op) {
  for (int y = row_begin; y < row_end; ++y) {
    for (int x = 0; x < out.w; ++x) {
      const auto* pa = a.at(y, x);
      const auto* pb = b.at(y, x);
      auto* po = out.at(y, x);
      for (int c = 0; c < out.c; ++c) po[c] = op(pa[c], pb[c], c);
    }
  }
}

// 3x3 max pooling, stride 2, padding 1, for rows [row_begin, row_end). `lowest` is the
// element type's least value, so that padding never wins.
template <typename View, typename T>
void maxpool3x3s2p1_rows(const View& in, const View& out, T lowest, int row_begin, int row_end) {
  for (int y = row_begin; y < row_end; ++y) {
    for (int x = 0; x < out.w; ++x) {
      T* o = out.at(y, x);
      for (int c = 0; c < out.c; ++c) o[c] = lowest;
      for (int ky = 0; ky < 3; ++ky) {
        const int iy = 2 * y - 1 + ky;
        if (iy < 0 || iy >= in.h) continue;
        for (int kx = 0; kx < 3; ++kx) {
          const int ix = 2 * x - 1 + kx;
          if (ix < 0 || ix >= in.w) continue;
          const T* v = in.at(iy, ix);
          for (int c = 0; c < out.c; ++c) o[c] = v[c] > o[c] ? v[c] : o[c];
        }
      }
    }
  }
}

}  // namespace panonav::kernels
