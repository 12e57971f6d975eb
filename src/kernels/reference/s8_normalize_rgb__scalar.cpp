// SPDX-License-Identifier: Apache-2.0
#include "kernels/s8_pointwise.hpp"
#include "kernels/s8_pointwise_body.hpp"
#include "kernels/s8_requant.hpp"

namespace panonav::kernels {

void s8_normalize_rgb__scalar(const float* rgb, std::size_t rgb_row_stride, const float mean[3],
                              const float std[3], float scale, std::int32_t zero_point,
                              const S8View& out, int row_begin, int row_end) {
  body_normalize_rows(rgb, rgb_row_stride, mean, std, scale, zero_point, out, row_begin, row_end);
}

}  // namespace panonav::kernels
