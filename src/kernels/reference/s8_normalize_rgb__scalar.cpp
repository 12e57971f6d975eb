// SPDX-License-Identifier: Apache-2.0
#include "kernels/s8_pointwise.hpp"
#include "kernels/s8_pointwise_body.hpp"
#include "kernels/s8_requant.hpp"

namespace panonav::kernels {

void s8_normalize_rgb__scalar(const float* rgb, std::size_t rgb_row_stride, const float mean[3],
                              const float std[3], float scale, std::int32_t zero_point,
                              const S8View& out, int row_begin, int row_end) {
  for (int y = row_begin; y < row_end; ++y) {
    const float* row = rgb + static_cast<std::size_t>(y) * rgb_row_stride;
    for (int x = 0; x < out.w; ++x) {
      std::int8_t* o = out.at(y, x);
      for (int c = 0; c < 3; ++c) {
        o[c] = body_quantize((row[3 * x + c] - mean[c]) / std[c], scale, zero_point);
      }
    }
  }
}

}  // namespace panonav::kernels
