// SPDX-License-Identifier: Apache-2.0
#include "kernels/f32_pointwise.hpp"
#include "kernels/f32_resize_body.hpp"

namespace panonav::kernels {
namespace {

template <bool kAccumulate, bool kResidual>
void resize_rows(const F32View& in, const F32View& out, const ResizeParams& p, int row_begin,
                 int row_end) {
  for (int y = row_begin; y < row_end; ++y) {
    const Tap ty = source_tap(y, in.h, out.h, p);
    for (int x = 0; x < out.w; ++x) {
      const Tap tx = source_tap(x, in.w, out.w, p);
      const float* r = nullptr;
      if constexpr (kResidual) {
        r = p.residual + (static_cast<std::size_t>(y) * static_cast<std::size_t>(out.w) +
                          static_cast<std::size_t>(x)) *
                             p.residual_pixel_stride;
      }
      blend_channels<kAccumulate, kResidual>(out.c, in.at(ty.i0, tx.i0), in.at(ty.i0, tx.i1),
                                             in.at(ty.i1, tx.i0), in.at(ty.i1, tx.i1), ty, tx,
                                             p.input_scale, r, p.residual_scale, out.at(y, x));
    }
  }
}

}  // namespace

// acc = input_scale * v: a multiply by 1 is exact, so one formula serves scaled and plain adds.
void f32_resize_bilinear__scalar(const F32View& in, const F32View& out, const ResizeParams& p,
                                 int row_begin, int row_end) {
  const bool res = p.residual != nullptr;
  if (p.accumulate) {
    res ? resize_rows<true, true>(in, out, p, row_begin, row_end)
        : resize_rows<true, false>(in, out, p, row_begin, row_end);
  } else {
    res ? resize_rows<false, true>(in, out, p, row_begin, row_end)
        : resize_rows<false, false>(in, out, p, row_begin, row_end);
  }
}

void f32_resize_sum__scalar(const F32View* in, const float* scales, int n, const F32View& out,
                            int row_begin, int row_end) {
  body_resize_sum_rows(in, scales, n, out, row_begin, row_end);
}

}  // namespace panonav::kernels
