// SPDX-License-Identifier: Apache-2.0
// The int8 pointwise loops of s8_pointwise_body.hpp compiled for AVX2. The tapped loops are
// integer only (the taps come precomputed); quantise, dequantise and normalise compute floats,
// each operation rounded as in the references (contraction off), so the bits equal theirs.
#include "kernels/s8_pointwise_body.hpp"

namespace panonav::kernels {

void s8_resize__avx2(const S8View& in, const S8View& out, const S8ResizeParams& p,
                     const S8ResizeTap* xt, const S8ResizeTap* yt, int rb, int re) {
  body_resize_rows(in, out, p, xt, yt, rb, re);
}
void s8_resize_sum__avx2(const S8View* in, const S8View& out, const S8ResizeSumParams& p,
                         const S8ResizeTap* const* xt, const S8ResizeTap* const* yt, int rb,
                         int re) {
  body_resize_sum_rows(in, out, p, xt, yt, rb, re);
}
void s8_add__avx2(const S8View& a, const S8View& b, const S8View& out, const S8AddParams& p, int rb,
                  int re) {
  body_add_rows(a, b, out, p, rb, re);
}
void s8_prelu_add__avx2(const S8View& a, const S8View& b, const S8View& out,
                        const S8PreluAddParams& p, int rb, int re) {
  body_prelu_add_rows(a, b, out, p, rb, re);
}

void s8_quantize__avx2(const F32View& in, float scale, std::int32_t zero_point, const S8View& out,
                       int rb, int re) {
  body_quantize_rows(in, scale, zero_point, out, rb, re);
}
void s8_dequantize__avx2(const S8View& in, float scale, std::int32_t zero_point, const F32View& out,
                         int rb, int re) {
  body_dequantize_rows(in, scale, zero_point, out, rb, re);
}
void s8_normalize__avx2(const float* rgb, std::size_t rgb_row_stride, const float mean[3],
                        const float std[3], float scale, std::int32_t zero_point, const S8View& out,
                        int rb, int re) {
  body_normalize_rows(rgb, rgb_row_stride, mean, std, scale, zero_point, out, rb, re);
}

}  // namespace panonav::kernels
