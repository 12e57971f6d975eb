// SPDX-License-Identifier: Apache-2.0
// The fp32 bilinear resize's tap rule and channel loop, written once and compiled into the
// reference and, with ISA flags (and contraction off), into the fast variant of the heads'
// fused resize-sum (x86/f32_resize_sum__avx512.cpp): the same IEEE operations in the same
// order in every build, so the same bits. Internal linkage on purpose, as
// s8_pointwise_body.hpp.
#pragma once

#include <cstddef>

#include "kernels/f32_pointwise.hpp"
#include "kernels/resize_source_tap.hpp"

namespace panonav::kernels {
namespace {

struct Tap {
  int i0, i1;
  float l0, l1;
};

// One axis of torch's bilinear coordinate rule (resize_source_tap.hpp) as fp32 weights.
Tap source_tap(int dst, int in_size, int out_size, const ResizeParams& p) {
  const ResizeSource s = resize_source(dst, in_size, out_size, p.mode, p.scale_factor);
  return Tap{s.i0, s.i1, 1.0f - s.l1, s.l1};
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

// out = sum_i scales[i] * resize(in[i]) (align corners), accumulated in the order of the
// inputs exactly as a first plain resize followed by accumulating ones (o = acc_0, then
// o = o + acc_i), but pixel by pixel: the output is written once instead of once per input.
// Taps are computed for chunks of 64 columns at a time.
inline void body_resize_sum_rows(const F32View* in, const float* scales, int n, const F32View& out,
                                 int row_begin, int row_end) {
  constexpr int kChunk = 64;
  constexpr int kMaxInputs = static_cast<int>(kF32ResizeSumMaxInputs);
  ResizeParams p;
  p.mode = ResizeMode::kAlignCorners;
  Tap tx[kMaxInputs][kChunk];
  for (int y = row_begin; y < row_end; ++y) {
    Tap ty[kMaxInputs];
    for (int i = 0; i < n; ++i) ty[i] = source_tap(y, in[i].h, out.h, p);
    for (int x0 = 0; x0 < out.w; x0 += kChunk) {
      const int xn = out.w - x0 < kChunk ? out.w - x0 : kChunk;
      for (int i = 0; i < n; ++i) {
        for (int x = 0; x < xn; ++x) tx[i][x] = source_tap(x0 + x, in[i].w, out.w, p);
      }
      for (int x = 0; x < xn; ++x) {
        float* o = out.at(y, x0 + x);
        for (int i = 0; i < n; ++i) {
          const F32View& v = in[i];
          const Tap a = ty[i], b = tx[i][x];
          if (i == 0) {
            blend_channels<false, false>(out.c, v.at(a.i0, b.i0), v.at(a.i0, b.i1),
                                         v.at(a.i1, b.i0), v.at(a.i1, b.i1), a, b, scales[i],
                                         nullptr, 0.0f, o);
          } else {
            blend_channels<true, false>(out.c, v.at(a.i0, b.i0), v.at(a.i0, b.i1), v.at(a.i1, b.i0),
                                        v.at(a.i1, b.i1), a, b, scales[i], nullptr, 0.0f, o);
          }
        }
      }
    }
  }
}

}  // namespace
}  // namespace panonav::kernels
