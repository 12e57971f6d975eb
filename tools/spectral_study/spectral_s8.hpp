// SPDX-License-Identifier: Apache-2.0
// The integer spectral 1x1 conv of FreDSNet's Spectra block and the requantisation after the
// inverse transform (docs/QUANTISATION.md, "The spectral path: float island vs integer"),
// bit-exact with tools/fredsnet/qfft.py (mid_conv, quantize_spectrum, requant_out).
//
// Between FixedRfft2Plan::forward and ::inverse, for every spectrum pixel (bin (k1, k), real
// part at column k, imaginary part at column Wf + k) of band b = band[k1][k]:
//   q[i]   = clamp(round(X[i] * qm[b] / 2^qn[b]), -127, 127)           int8, symmetric per band
//   acc[o] = bias[b][o] + sum_i w[o][i] * q[i]                           int32, exact
//   G[o]   = clamp(round(acc * gm / 2^gn), -2^27, 2^27), (gm, gn) = the band's positive or, for
//            acc < 0, negative (PReLU) multiplier of channel o               int32 inverse input
// and after the inverse, per pixel and channel (the outConv input r + a as int8):
//   out = clamp(z_out + round(r * m_r + (a - z_a) * m_a, shift), -128, 127).
// "round" is round half away from zero of the exact int64 value. The multipliers and the
// band scales are computed offline (tools/fredsnet/qfft.py SpectralParams) from float scales.
#pragma once

#include <cstddef>
#include <cstdint>

namespace panonav::fft {

inline constexpr int kSpectralMaxChannels = 1024;

struct SpectralS8Params {
  int h = 0;                             // spectrum rows (the image's H)
  int bins = 0;                          // W/2 + 1
  int cin = 0;                           // midConv input channels (<= kSpectralMaxChannels)
  int cout = 0;                          // midConv output channels
  const std::uint8_t* band = nullptr;    // [h][bins]
  const std::int32_t* q_mult = nullptr;  // [bands][2]: multiplier, shift (1..62)
  const std::int8_t* weights = nullptr;  // [cout][cin], in [-127, 127]
  const std::int32_t* bias = nullptr;    // [bands][cout] at scale s_band * s_w[o]
  const std::int32_t* g_mult = nullptr;  // [bands][4][cout]: m, n, negative m, negative n
  std::int32_t a_zero_point = 0;
  std::int32_t out_zero_point = 0;
  std::int32_t out_r_multiplier = 0;
  std::int32_t out_a_multiplier = 0;
  int out_shift = 1;
};

// Spectrum rows [row_begin, row_end): `spec` H x 2*bins x cin int32 (pixel stride in
// elements), `g` H x 2*bins x cout int32. Thread-safe for disjoint row ranges.
void spectral_s8_mid_conv(const SpectralS8Params& p, const std::int32_t* spec,
                          std::size_t spec_pixel_stride, std::int32_t* g,
                          std::size_t g_pixel_stride, int row_begin, int row_end);

// Pixels [pixel_begin, pixel_end) of the H x W output, `r` (inverse output, cout channels),
// `a` (the block input, cout channels) and `out` dense pixel runs with the given strides.
void spectral_s8_output(const SpectralS8Params& p, const std::int32_t* r, std::size_t r_stride,
                        const std::int8_t* a, std::size_t a_stride, std::int8_t* out,
                        std::size_t out_stride, int pixel_begin, int pixel_end);

}  // namespace panonav::fft
