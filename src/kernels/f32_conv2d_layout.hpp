// SPDX-License-Identifier: Apache-2.0
// Where everything lives in a packed convolution; shared by packing, sizing and the run.
#pragma once

#include <cstddef>

#include "kernels/f32_conv2d_packed.hpp"

namespace panonav::kernels {

// Tiles never exceed this many pixels (sizes the driver's per-tile arrays).
inline constexpr int kF32Conv2dMaxMr = 16;

struct F32Conv2dLayout {
  int taps = 0;
  int kc = 0;
  int chunks = 0;
  int blocks = 0;
  int tiles = 0;
  int group_blocks = 0;
  std::size_t block_floats = 0;  // weights of one full block: taps * cin (kDot: padded) * nr
  // Offsets in bytes from the start of the packed buffer, each 64-byte aligned.
  std::size_t weights_offset = 0;
  std::size_t bias_offset = 0;
  std::size_t slopes_offset = 0;
  std::size_t zeros_offset = 0;
  std::size_t total_bytes = 0;
};

// Requires f32_conv2d_check_shape(shape) to have passed and a sane ukernel.
F32Conv2dLayout f32_conv2d_layout(const Conv2dShape& shape, const F32Conv2dUkernel& ukernel);

// Output channels of block b, and the width of its packed rows: vector-padded for kChannels,
// exact for kDot (whose rows run along input channels instead).
inline int f32_conv2d_block_channels(const Conv2dShape& s, int nr, int b) {
  const int left = s.cout - b * nr;
  return left < nr ? left : nr;
}
inline int f32_conv2d_block_width(const Conv2dShape& s, const F32Conv2dUkernel& k, int b) {
  const int nc = f32_conv2d_block_channels(s, k.nr, b);
  if (k.kind == F32Conv2dUkernelKind::kDot) return nc;
  return (nc + k.vw - 1) / k.vw * k.vw;
}

}  // namespace panonav::kernels
