// SPDX-License-Identifier: Apache-2.0
#include "kernels/pointwise.hpp"

namespace panonav::kernels {
namespace {

struct Tap {
  int i0, i1;
  float l0, l1;
};

// One axis of torch's bilinear coordinate rule (UpSampleKernel's compute_source_index and
// its neighbour/lambda choice), in float as torch computes it for float tensors.
Tap source_tap(int dst, int in_size, int out_size, const ResizeParams& p) {
  float src;
  if (p.mode == ResizeMode::kAlignCorners) {
    const float scale =
        out_size > 1 ? static_cast<float>(in_size - 1) / static_cast<float>(out_size - 1) : 0.0f;
    src = scale * static_cast<float>(dst);
  } else {
    const float scale = static_cast<float>(1.0 / static_cast<double>(p.scale_factor));
    src = scale * (static_cast<float>(dst) + 0.5f) - 0.5f;
    if (src < 0.0f) src = 0.0f;
  }
  Tap t;
  t.i0 = static_cast<int>(src);
  if (t.i0 > in_size - 1) t.i0 = in_size - 1;
  t.i1 = t.i0 + (t.i0 < in_size - 1 ? 1 : 0);
  t.l1 = src - static_cast<float>(t.i0);
  t.l0 = 1.0f - t.l1;
  return t;
}

// The channel loop with the epilogue's choices hoisted out, so each variant is a straight
// vectorisable loop: the full-resolution head resizes move hundreds of MB per frame.
template <bool kAccumulate, bool kResidual>
void blend_channels(int c, const float* __restrict v00, const float* __restrict v01,
                    const float* __restrict v10, const float* __restrict v11, Tap ty, Tap tx,
                    float scale, const float* __restrict r, float rscale, float* __restrict o) {
  for (int k = 0; k < c; ++k) {
    const float v =
        ty.l0 * (tx.l0 * v00[k] + tx.l1 * v01[k]) + ty.l1 * (tx.l0 * v10[k] + tx.l1 * v11[k]);
    float acc = scale * v;
    if constexpr (kResidual) acc += rscale * r[k];
    if constexpr (kAccumulate) {
      o[k] = o[k] + acc;
    } else {
      o[k] = acc;
    }
  }
}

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

}  // namespace panonav::kernels
