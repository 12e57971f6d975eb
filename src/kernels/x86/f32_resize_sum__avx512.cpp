// SPDX-License-Identifier: Apache-2.0
// The fused fp32 resize-sum of f32_resize_body.hpp compiled for AVX-512 (contraction off: the
// same multiplies and adds as the reference, so the same bits, 16 lanes at a time).
#include "kernels/f32_resize_body.hpp"

namespace panonav::kernels {

void f32_resize_sum__avx512(const F32View* in, const float* scales, int n, const F32View& out,
                            int row_begin, int row_end) {
  body_resize_sum_rows(in, scales, n, out, row_begin, row_end);
}

}  // namespace panonav::kernels
