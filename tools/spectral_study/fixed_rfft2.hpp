// SPDX-License-Identifier: Apache-2.0
// Fixed-point real 2-D FFT and its inverse for the integer spectral path of FreDSNet's
// FourierUnit (docs/QUANTISATION.md, "The spectral path: float island vs integer"). Same
// shapes, layout and normalisation as Rfft2Plan (torch "backward": forward unscaled, inverse
// divided by H*W; spectrum H x 2*Wf, real parts in columns [0, Wf), imaginary in [Wf, 2*Wf)),
// integer data throughout, no floating point at run time, bit-exact with
// tools/fredsnet/qfft.py.
//
// Scaling (proven bounds, no saturation for any input):
// - forward: int8 q with zero point z enters as x = (q - z) * 2^F, F = frac_bits() the largest
//   with H * W * 255 * 2^F <= 2^30, so every intermediate and output component (a partial DFT
//   sum, at most H * W * max|x| plus rounding) is below 2^31. No stage scales. One spectrum
//   step is s_in / 2^F.
// - inverse: input components must lie in [-kInverseLimit, kInverseLimit] = +-2^27. Every
//   radix-r stage divides by r and the complex-to-real split by 2, in the rounding of the
//   stage's twiddle product, so magnitudes never exceed 2 * sqrt(2) * 2^27 (< 2^29) and the
//   output is torch's irfft2 at the input's scale.
// Rounding: every product sum is exact in int64 and rounded once, round half away from zero
// (kernels/s8_requant.hpp's rule). Twiddles: Q30, round_half_away(cos, sin * 2^30) of the
// double angle at plan time, exact (0, +-2^30) at multiples of a quarter turn. Radix 4 stages,
// then one radix 2 if log2 n is odd (self-sorting Stockham, as complex_fft.cpp).
//
// Sizes: H and W powers of two, W >= 2, H * W <= 2^22 (sizes init() rejects: use the float
// path). Memory and threading contract as Rfft2Plan: persistent 64-byte aligned, scratch of
// scratch_bytes(h, w, c_end - c_begin) (smaller aborts), thread-safe for disjoint channel
// ranges with separate scratch, no heap allocation after init.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "panonav/status.hpp"

namespace panonav::fft {

class FixedRfft2Plan {
 public:
  static constexpr int kTwiddleBits = 30;
  static constexpr std::int32_t kInverseLimit = std::int32_t{1} << 27;

  // F for an H x W plan, or -1 for sizes init() rejects.
  static int frac_bits_for(int h, int w);
  static std::size_t persistent_bytes(int h, int w);
  static std::size_t scratch_bytes(int h, int w, int channels);

  Status init(int h, int w, std::span<std::byte> persistent);

  int height() const { return h_; }
  int width() const { return w_; }
  int spectrum_width() const { return 2 * (w_ / 2 + 1); }
  int frac_bits() const { return f_; }

  // in: H x W int8 view (pixel stride in elements), zero point z in [-128, 127]; out: H x 2*Wf
  // int32 view. Channels [c_begin, c_end). `out` doubles as the intermediate.
  void forward(const std::int8_t* in, std::size_t in_pixel_stride, std::int32_t zero_point,
               std::int32_t* out, std::size_t out_pixel_stride, int c_begin, int c_end,
               std::span<std::byte> scratch) const;

  // in: H x 2*Wf int32 spectrum (components within +-kInverseLimit); out: H x W int32.
  // irfft2 semantics (the imaginary parts of bins 0 and W/2 after the column transform are
  // ignored), divided by H*W.
  void inverse(const std::int32_t* in, std::size_t in_pixel_stride, std::int32_t* out,
               std::size_t out_pixel_stride, int c_begin, int c_end,
               std::span<std::byte> scratch) const;

 private:
  int h_ = 0;
  int w_ = 0;
  int f_ = 0;
  const void* state_ = nullptr;
};

namespace detail {

// round(p / 2^n), ties away from zero, in the branch-free biased form (p + 2^(n-1) - [p < 0])
// >> n (arithmetic shift); 1 <= n <= 62, |p| < 2^62. Equal to kernels::s8_rounding_rshift.
inline std::int64_t fixed_round_shift(std::int64_t p, int n) {
  return (p + (std::int64_t{1} << (n - 1)) - static_cast<std::int64_t>(p < 0)) >> n;
}

// exp(-2 pi i k / n) in Q30.
void fixed_unit_root(std::int64_t k, std::int64_t n, std::int32_t& re, std::int32_t& im);

}  // namespace detail

}  // namespace panonav::fft
