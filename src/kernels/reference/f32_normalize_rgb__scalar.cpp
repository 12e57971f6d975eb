// SPDX-License-Identifier: Apache-2.0
#include "kernels/f32_pointwise.hpp"

namespace panonav::kernels {

void f32_normalize_rgb__scalar(const float* rgb, std::size_t rgb_row_stride, const float mean[3],
                               const float std[3], const F32View& out, int row_begin, int row_end) {
  for (int y = row_begin; y < row_end; ++y) {
    const float* row = rgb + static_cast<std::size_t>(y) * rgb_row_stride;
    for (int x = 0; x < out.w; ++x) {
      float* o = out.at(y, x);
      // Division, not a reciprocal multiply: PyTorch's (x - mean) / std rounds this way.
      for (int c = 0; c < 3; ++c) o[c] = (row[3 * x + c] - mean[c]) / std[c];
    }
  }
}

}  // namespace panonav::kernels
