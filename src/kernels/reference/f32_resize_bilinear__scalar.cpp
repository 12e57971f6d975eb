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

}  // namespace

void f32_resize_bilinear__scalar(const F32View& in, const F32View& out, const ResizeParams& p,
                                 int row_begin, int row_end) {
  for (int y = row_begin; y < row_end; ++y) {
    const Tap ty = source_tap(y, in.h, out.h, p);
    for (int x = 0; x < out.w; ++x) {
      const Tap tx = source_tap(x, in.w, out.w, p);
      const float* v00 = in.at(ty.i0, tx.i0);
      const float* v01 = in.at(ty.i0, tx.i1);
      const float* v10 = in.at(ty.i1, tx.i0);
      const float* v11 = in.at(ty.i1, tx.i1);
      float* o = out.at(y, x);
      const float* r =
          p.residual ? p.residual + (static_cast<std::size_t>(y) * static_cast<std::size_t>(out.w) +
                                     static_cast<std::size_t>(x)) *
                                        p.residual_pixel_stride
                     : nullptr;
      for (int c = 0; c < out.c; ++c) {
        const float v =
            ty.l0 * (tx.l0 * v00[c] + tx.l1 * v01[c]) + ty.l1 * (tx.l0 * v10[c] + tx.l1 * v11[c]);
        float acc = p.input_scale == 1.0f ? v : p.input_scale * v;
        if (r != nullptr) acc += p.residual_scale * r[c];
        o[c] = p.accumulate ? o[c] + acc : acc;
      }
    }
  }
}

}  // namespace panonav::kernels
