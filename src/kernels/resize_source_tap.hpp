// SPDX-License-Identifier: Apache-2.0
// torch's bilinear source coordinate for one output index along one axis (UpSampleKernel's
// compute_source_index and its neighbour/lambda choice), in float as torch computes it for
// float tensors. The fp32 resizes use the fraction as is; the int8 resizes round it to their
// fixed-point weights, so both follow one coordinate rule. Internal linkage on purpose: the
// files that include it are compiled with different ISA flags, and the rule must compile to
// the same IEEE operations in each (an inline function with external linkage would leave the
// linker to pick one of the differently compiled copies).
#pragma once

#include "kernels/f32_pointwise.hpp"

namespace panonav::kernels {
namespace {

struct ResizeSource {
  int i0, i1;  // the two neighbours (equal at the last index)
  float l1;    // the weight of i1, in [0, 1)
};

ResizeSource resize_source(int dst, int in_size, int out_size, ResizeMode mode,
                           float scale_factor) {
  float src;
  if (mode == ResizeMode::kAlignCorners) {
    const float scale =
        out_size > 1 ? static_cast<float>(in_size - 1) / static_cast<float>(out_size - 1) : 0.0f;
    src = scale * static_cast<float>(dst);
  } else {
    const float scale = static_cast<float>(1.0 / static_cast<double>(scale_factor));
    src = scale * (static_cast<float>(dst) + 0.5f) - 0.5f;
    if (src < 0.0f) src = 0.0f;
  }
  ResizeSource s;
  s.i0 = static_cast<int>(src);
  if (s.i0 > in_size - 1) s.i0 = in_size - 1;
  s.i1 = s.i0 + (s.i0 < in_size - 1 ? 1 : 0);
  s.l1 = src - static_cast<float>(s.i0);
  return s;
}

}  // namespace
}  // namespace panonav::kernels
