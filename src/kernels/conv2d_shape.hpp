// SPDX-License-Identifier: Apache-2.0
// What every 2-D convolution of the library shares, fp32 (f32_conv2d.hpp) and int8
// (s8_conv2d.hpp): the geometry, the padding and the fused epilogue's kinds.
#pragma once

#include <cstdint>

namespace panonav::kernels {

enum class Padding : std::uint8_t { kZero, kCircular };  // circular wraps both axes
enum class Activation : std::uint8_t { kNone, kRelu, kPrelu };
// Where an optional residual tensor is added relative to the activation:
//   kBeforeActivation: out = act(conv + residual_scale * residual)   (ResNet blocks)
//   kAfterActivation:  out = act(conv) + residual_scale * residual   (FastFC, decoder links)
enum class ResidualMode : std::uint8_t { kNone, kBeforeActivation, kAfterActivation };

struct Conv2dShape {
  int in_h = 0, in_w = 0, cin = 0;
  int out_h = 0, out_w = 0, cout = 0;
  int kh = 1, kw = 1;
  int stride = 1;
  int pad = 0;  // same on all four sides
  Padding padding = Padding::kZero;
};

// Source row or column of padded coordinate i on an axis of n, or -1 for a zero-padding
// position. Circular padding wraps any distance (a pad larger than the axis wraps more than
// once); the division runs only for such wide pads, so the usual case costs two compares.
inline int conv2d_source_index(int i, int n, Padding padding) {
  if (i >= 0 && i < n) return i;
  if (padding == Padding::kZero) return -1;
  if (i < 0 && i >= -n) return i + n;
  if (i >= n && i < 2 * n) return i - n;
  const int r = i % n;
  return r < 0 ? r + n : r;
}

}  // namespace panonav::kernels
