// SPDX-License-Identifier: Apache-2.0
#include "spectral_study/spectral_s8.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>

#include "spectral_study/fixed_rfft2.hpp"

namespace panonav::fft {

using detail::fixed_round_shift;

void spectral_s8_mid_conv(const SpectralS8Params& p, const std::int32_t* spec,
                          std::size_t spec_pixel_stride, std::int32_t* g,
                          std::size_t g_pixel_stride, int row_begin, int row_end) {
  if (p.cin < 1 || p.cin > kSpectralMaxChannels) {
    std::fprintf(stderr, "panonav spectral_s8: %d input channels, 1..%d supported\n", p.cin,
                 kSpectralMaxChannels);
    std::abort();
  }
  std::int8_t q[kSpectralMaxChannels];
  constexpr std::int64_t kLimit = FixedRfft2Plan::kInverseLimit;
  const int cols = 2 * p.bins;
  const std::size_t cout = static_cast<std::size_t>(p.cout);
  for (int y = row_begin; y < row_end; ++y) {
    for (int x = 0; x < cols; ++x) {
      const int b = p.band[static_cast<std::size_t>(y) * p.bins + (x % p.bins)];
      const std::size_t px = static_cast<std::size_t>(y) * cols + x;
      const std::int32_t* in = spec + px * spec_pixel_stride;
      const std::int64_t qm = p.q_mult[2 * b];
      const int qn = p.q_mult[2 * b + 1];
      for (int i = 0; i < p.cin; ++i) {
        const std::int64_t v = fixed_round_shift(in[i] * qm, qn);
        q[i] = static_cast<std::int8_t>(std::clamp<std::int64_t>(v, -127, 127));
      }
      const std::int32_t* bias = p.bias + static_cast<std::size_t>(b) * cout;
      const std::int32_t* gm = p.g_mult + static_cast<std::size_t>(b) * 4 * cout;
      std::int32_t* out = g + px * g_pixel_stride;
      for (std::size_t o = 0; o < cout; ++o) {
        const std::int8_t* w = p.weights + o * static_cast<std::size_t>(p.cin);
        std::int32_t acc = 0;
        for (int i = 0; i < p.cin; ++i) acc += static_cast<std::int32_t>(w[i]) * q[i];
        acc += bias[o];
        const bool neg = acc < 0;
        const std::int64_t m = neg ? gm[2 * cout + o] : gm[o];
        const int n = neg ? gm[3 * cout + o] : gm[cout + o];
        const std::int64_t v = fixed_round_shift(acc * m, n);
        out[o] = static_cast<std::int32_t>(std::clamp(v, -kLimit, kLimit));
      }
    }
  }
}

void spectral_s8_output(const SpectralS8Params& p, const std::int32_t* r, std::size_t r_stride,
                        const std::int8_t* a, std::size_t a_stride, std::int8_t* out,
                        std::size_t out_stride, int pixel_begin, int pixel_end) {
  const std::int64_t mr = p.out_r_multiplier;
  const std::int64_t ma = p.out_a_multiplier;
  for (int i = pixel_begin; i < pixel_end; ++i) {
    const std::size_t u = static_cast<std::size_t>(i);
    const std::int32_t* rp = r + u * r_stride;
    const std::int8_t* ap = a + u * a_stride;
    std::int8_t* op = out + u * out_stride;
    for (int c = 0; c < p.cout; ++c) {
      const std::int64_t s = rp[c] * mr + (static_cast<std::int64_t>(ap[c]) - p.a_zero_point) * ma;
      const std::int64_t v = fixed_round_shift(s, p.out_shift) + p.out_zero_point;
      op[c] = static_cast<std::int8_t>(std::clamp<std::int64_t>(v, -128, 127));
    }
  }
}

}  // namespace panonav::fft
