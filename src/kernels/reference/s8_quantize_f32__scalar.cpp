// SPDX-License-Identifier: Apache-2.0
#include "kernels/s8_pointwise.hpp"
#include "kernels/s8_pointwise_body.hpp"
#include "kernels/s8_requant.hpp"

namespace panonav::kernels {

void s8_quantize_f32__scalar(const F32View& in, float scale, std::int32_t zero_point,
                             const S8View& out, int row_begin, int row_end) {
  for (int y = row_begin; y < row_end; ++y) {
    for (int x = 0; x < out.w; ++x) {
      const float* i = in.at(y, x);
      std::int8_t* o = out.at(y, x);
      for (int c = 0; c < out.c; ++c) o[c] = body_quantize(i[c], scale, zero_point);
    }
  }
}

void s8_dequantize_f32__scalar(const S8View& in, float scale, std::int32_t zero_point,
                               const F32View& out, int row_begin, int row_end) {
  for (int y = row_begin; y < row_end; ++y) {
    for (int x = 0; x < out.w; ++x) {
      const std::int8_t* i = in.at(y, x);
      float* o = out.at(y, x);
      for (int c = 0; c < out.c; ++c) o[c] = s8_dequantize(i[c], scale, zero_point);
    }
  }
}

}  // namespace panonav::kernels
