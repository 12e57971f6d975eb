// SPDX-License-Identifier: Apache-2.0
// The 1-D sampling tables behind ResizePlan: for each output sample along one axis, which source
// samples it reads and with what weights. Separable filters make a 2-D resize two 1-D passes.
#pragma once

#include <cstdint>

#include "vision/resize.hpp"

namespace panonav::vision::detail {

// Taps per output sample (the widest footprint) for resampling `in` samples to `out`.
int resize_tap_count(ResizeFilter filter, int in, int out);

// Fills index[out * taps] and weight[out * taps]. Every index is a valid source sample (borders
// are clamped); a footprint narrower than `taps` is padded with weight 0. The weights of each
// output sample sum to 1.
void fill_resize_taps(ResizeFilter filter, int in, int out, int taps, std::int32_t* index,
                      float* weight);

}  // namespace panonav::vision::detail
