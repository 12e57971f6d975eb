// SPDX-License-Identifier: Apache-2.0
// The contract between the convolution driver (f32_conv2d.cpp) and its micro-kernels: one call
// computes one register tile of m consecutive output pixels x nc output channels over one
// reduction chunk. Micro-kernels are plain functions: no allocation, no dispatch, no state.
#pragma once

#include <cstddef>
#include <cstdint>

#include "kernels/conv2d_shape.hpp"
#include "kernels/f32_conv2d_packed.hpp"

namespace panonav::kernels {

struct F32Conv2dMicroArgs {
  // Input, already offset to the chunk's first channel. With a_step == 0: for each of n_taps
  // active taps, m pointers (one per output pixel, a padding tap points at zeros), a[t * m + i].
  // With a_step != 0 the tile is uniform (one output row, no padding inside it): one pointer per
  // tap, a[t], and pixel i reads a[t] + i * a_step.
  const float* const* a = nullptr;
  std::size_t a_step = 0;
  const std::uint32_t* tap = nullptr;  // [n_taps] tap index within the packed chunk
  std::size_t n_taps = 0;
  std::size_t kc = 0;  // channels in this chunk (sets the weights' per-tap stride)
  // Consecutive values each tap entry reads from its input pointers and the weights: kc, or
  // kw * kc when a uniform tile over a dense input merges the kw taps of a kernel row (they are
  // contiguous in both; same products in the same order, so the same bits).
  std::size_t k_len = 0;
  // Packed weights of this block and chunk. kChannels: [tap][kc][nrb], nrb = nc rounded up to
  // vw. kDot: [tap][ceil(kc / vw)][nc][vw], zero-padded. Aligned to the vector size.
  const float* w = nullptr;
  std::size_t m = 0;   // pixels, 1..mr
  std::size_t nc = 0;  // output channels, 1..nr
  // Output tile: pixel i, channel j at c[i * c_stride + j].
  float* c = nullptr;
  std::size_t c_stride = 0;
  bool load_c = false;          // start from c (a partial sum, or accumulate) instead of zero
  const float* bias = nullptr;  // [nrb], added before the first product; nullptr: none
  bool last = false;            // final chunk: apply the epilogue; otherwise store the raw sum
  Activation activation = Activation::kNone;
  const float* slopes = nullptr;  // [nrb] for kPrelu
  ResidualMode residual_mode = ResidualMode::kNone;
  const float* r = nullptr;  // residual pixel i, channel j at r[i * r_stride + j]
  std::size_t r_stride = 0;
  float r_scale = 1.0f;
};

// Declarations of every micro-kernel, from the one list.
#define PANONAV_F32_CONV2D_UKERNEL(isa, kind, mr, nr, vw, fn) void fn(const F32Conv2dMicroArgs& p);
#include "kernels/f32_conv2d_ukernels.inc"
#undef PANONAV_F32_CONV2D_UKERNEL

}  // namespace panonav::kernels
