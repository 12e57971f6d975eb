// SPDX-License-Identifier: Apache-2.0
// The contract between the int8 convolution driver and its micro-kernels: one call computes
// one register tile of m consecutive output pixels x nc output channels over every tap and
// input channel, then requantises and stores it. Plain functions: no allocation, no state.
#pragma once

#include <cstddef>
#include <cstdint>

#include "kernels/s8_conv2d_packed.hpp"

namespace panonav::kernels {

struct S8Conv2dMicroArgs {
  // For each of n_taps taps, m input pointers (one per output pixel; a zero-padding tap points
  // at the packed zero-point row): a[t * m + i], each at the pixel's first channel.
  const std::int8_t* const* a = nullptr;
  std::size_t n_taps = 0;
  std::size_t kc = 0;  // input channels read from each pointer
  // This block's packed weights: tap t, group g, channel j, element e at
  // w[t * w_tap_stride + g * w_group_stride + j * group + e].
  const std::int8_t* w = nullptr;
  std::size_t w_tap_stride = 0;
  std::size_t w_group_stride = 0;  // nr * group
  std::size_t m = 0;               // pixels, 1..mr
  std::size_t nc = 0;              // output channels, 1..nr
  std::int8_t* c = nullptr;        // pixel i, channel j at c[i * c_stride + j]
  std::size_t c_stride = 0;
  // [nr] each, from the block's first channel (padded lanes hold harmless values).
  const std::int32_t* bias = nullptr;
  const std::int32_t* multiplier = nullptr;
  const std::int32_t* rshift = nullptr;
  const std::int32_t* neg_multiplier = nullptr;
  const std::int32_t* neg_rshift = nullptr;
  std::int32_t zero_point = 0;
  std::int32_t qmin = -128;
  std::int32_t qmax = 127;
};

#define PANONAV_S8_CONV2D_UKERNEL(isa, ext, mr, nr, lanes, group, offset, fn) \
  void fn(const S8Conv2dMicroArgs& p);
#include "kernels/s8_conv2d_ukernels.inc"
#undef PANONAV_S8_CONV2D_UKERNEL

}  // namespace panonav::kernels
