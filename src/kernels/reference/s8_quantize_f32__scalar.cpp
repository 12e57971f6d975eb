// SPDX-License-Identifier: Apache-2.0
#include "kernels/s8_pointwise.hpp"
#include "kernels/s8_pointwise_body.hpp"
#include "kernels/s8_requant.hpp"

namespace panonav::kernels {

void s8_quantize_f32__scalar(const F32View& in, float scale, std::int32_t zero_point,
                             const S8View& out, int row_begin, int row_end) {
  body_quantize_rows(in, scale, zero_point, out, row_begin, row_end);
}

void s8_dequantize_f32__scalar(const S8View& in, float scale, std::int32_t zero_point,
                               const F32View& out, int row_begin, int row_end) {
  body_dequantize_rows(in, scale, zero_point, out, row_begin, row_end);
}

}  // namespace panonav::kernels
