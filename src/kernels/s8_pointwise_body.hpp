// SPDX-License-Identifier: Apache-2.0
// The per-pixel channel loops of the int8 pointwise operators, written once and compiled both
// into the scalar references and, with ISA flags, into the fast variants
// (x86/s8_pointwise__avx2.cpp, __avx512.cpp): integer arithmetic only, so every compilation
// gives the same bits. Internal linkage on purpose: each translation unit keeps its own copy,
// built with its own flags. Rounding uses the biased form (p + 2^(n-1) - [p < 0]) >> n, which
// equals s8_rounding_rshift (ties away from zero) and vectorises without a branch.
#pragma once

#include <cstdint>

#include "kernels/s8_add.hpp"
#include "kernels/s8_pointwise.hpp"
#include "kernels/s8_requant.hpp"

namespace panonav::kernels {
namespace {

// Runs f(k) for k < c: blocks of 16 with a constant trip count (the vectoriser then handles
// tensors of 16 channels, the heads' width, with full vectors), then the remainder.
template <typename F>
inline void body_channels(int c, F&& f) {
  int k0 = 0;
  for (; k0 + 16 <= c; k0 += 16) {
    for (int k = k0; k < k0 + 16; ++k) f(k);
  }
  for (int k = k0; k < c; ++k) f(k);
}

// s8_quantize(x, scale, zero_point) exactly (same float division, ties away from zero, NaN to
// the zero point, saturation), without a libm call so that it inlines and vectorises: beyond
// |x / scale| = 1024 every result saturates, so the quotient is clamped there first, where
// truncation to int and the fraction x - trunc(x) are exact.
inline std::int8_t body_quantize(float x, float scale, std::int32_t zero_point) {
  float d = x / scale;
  const bool nan = !(d == d);
  d = nan ? 0.0f : d;
  d = d < -1024.0f ? -1024.0f : d;
  d = d > 1024.0f ? 1024.0f : d;
  std::int32_t i = static_cast<std::int32_t>(d);
  const float frac = d - static_cast<float>(i);
  i += frac >= 0.5f ? 1 : 0;
  i -= frac <= -0.5f ? 1 : 0;
  std::int32_t q = i + zero_point;
  q = q < -128 ? -128 : q;
  q = q > 127 ? 127 : q;
  return static_cast<std::int8_t>(nan ? zero_point : q);
}

inline std::int64_t body_round(std::int64_t p, int n) {
  return (p + (std::int64_t{1} << (n - 1)) - (p < 0 ? 1 : 0)) >> n;
}

inline std::int8_t body_clamp(std::int64_t v, std::int32_t lo, std::int32_t hi) {
  v = v < lo ? lo : v;
  v = v > hi ? hi : v;
  return static_cast<std::int8_t>(v);
}

// One output pixel of the bilinear resize.
inline void body_resize_pixel(const std::int8_t* __restrict v00, const std::int8_t* __restrict v01,
                              const std::int8_t* __restrict v10, const std::int8_t* __restrict v11,
                              S8ResizeTap ty, S8ResizeTap tx, const S8ResizeParams& p,
                              std::int8_t* __restrict o, int c) {
  const std::int32_t w00 = ty.w0 * tx.w0, w01 = ty.w0 * tx.w1;
  const std::int32_t w10 = ty.w1 * tx.w0, w11 = ty.w1 * tx.w1;
  const std::int32_t z = p.in_zero_point;
  const std::int64_t m = p.multiplier;
  const int n = p.rshift;
  const std::int32_t zo = p.out_zero_point;
  body_channels(c, [&](int k) {
    const std::int32_t acc =
        w00 * (v00[k] - z) + w01 * (v01[k] - z) + w10 * (v10[k] - z) + w11 * (v11[k] - z);
    o[k] = body_clamp(body_round(acc * m, n) + zo, -128, 127);
  });
}

// One input's contribution to a resize sum, then the final requantisation.
inline void body_resize_sum_accumulate(const std::int8_t* __restrict v00,
                                       const std::int8_t* __restrict v01,
                                       const std::int8_t* __restrict v10,
                                       const std::int8_t* __restrict v11, S8ResizeTap ty,
                                       S8ResizeTap tx, std::int32_t z, std::int64_t m,
                                       std::int64_t* __restrict sum, int c) {
  const std::int32_t w00 = ty.w0 * tx.w0, w01 = ty.w0 * tx.w1;
  const std::int32_t w10 = ty.w1 * tx.w0, w11 = ty.w1 * tx.w1;
  body_channels(c, [&](int k) {
    const std::int32_t acc =
        w00 * (v00[k] - z) + w01 * (v01[k] - z) + w10 * (v10[k] - z) + w11 * (v11[k] - z);
    sum[k] += acc * m;
  });
}

inline void body_resize_sum_finish(const std::int64_t* __restrict sum, int rshift, std::int32_t zo,
                                   std::int8_t* __restrict o, int c) {
  body_channels(c, [&](int k) { o[k] = body_clamp(body_round(sum[k], rshift) + zo, -128, 127); });
}

// One pixel of s8_add's rule (s8_add.hpp).
inline void body_add_pixel(const std::int8_t* __restrict a, const std::int8_t* __restrict b,
                           const S8AddParams& p, std::int8_t* __restrict o, int c) {
  const std::int64_t ma = p.a_multiplier, mb = p.b_multiplier;
  const std::int32_t za = p.a_zero_point, zb = p.b_zero_point, zo = p.out_zero_point;
  const std::int32_t lo = p.qmin, hi = p.qmax;
  const int n = p.rshift;
  body_channels(c, [&](int k) {
    const std::int64_t sum = (a[k] - za) * ma + (b[k] - zb) * mb;
    o[k] = body_clamp(body_round(sum, n) + zo, lo, hi);
  });
}

// One pixel of the PReLU add.
inline void body_prelu_add_pixel(const std::int8_t* __restrict a, const std::int8_t* __restrict b,
                                 const S8PreluAddParams& p, std::int8_t* __restrict o, int c) {
  const std::int32_t za = p.a_zero_point, zb = p.b_zero_point, zo = p.out_zero_point;
  const std::int64_t mpos = p.a_multiplier, mb = p.b_multiplier;
  const std::int32_t* __restrict mneg = p.a_neg_multiplier;
  const int n = p.rshift;
  body_channels(c, [&](int k) {
    const std::int32_t da = a[k] - za;
    const std::int64_t ma = da < 0 ? mneg[k] : mpos;
    const std::int64_t sum = da * ma + std::int64_t{b[k] - zb} * mb;
    o[k] = body_clamp(body_round(sum, n) + zo, -128, 127);
  });
}

}  // namespace
}  // namespace panonav::kernels

namespace panonav::kernels {
namespace {

// The row loops of the fast variants: every tap precomputed (xt[out.w], yt[out.h] per input).
inline void body_resize_rows(const S8View& in, const S8View& out, const S8ResizeParams& p,
                             const S8ResizeTap* xt, const S8ResizeTap* yt, int row_begin,
                             int row_end) {
  for (int y = row_begin; y < row_end; ++y) {
    const S8ResizeTap ty = yt[y];
    for (int x = 0; x < out.w; ++x) {
      const S8ResizeTap tx = xt[x];
      body_resize_pixel(in.at(ty.i0, tx.i0), in.at(ty.i0, tx.i1), in.at(ty.i1, tx.i0),
                        in.at(ty.i1, tx.i1), ty, tx, p, out.at(y, x), out.c);
    }
  }
}

inline void body_resize_sum_rows(const S8View* in, const S8View& out, const S8ResizeSumParams& p,
                                 const S8ResizeTap* const* xt, const S8ResizeTap* const* yt,
                                 int row_begin, int row_end) {
  constexpr int kBlock = 64;
  std::int64_t sum[kBlock];
  for (int y = row_begin; y < row_end; ++y) {
    for (int x = 0; x < out.w; ++x) {
      std::int8_t* o = out.at(y, x);
      for (int c0 = 0; c0 < out.c; c0 += kBlock) {
        const int cn = out.c - c0 < kBlock ? out.c - c0 : kBlock;
        for (int k = 0; k < cn; ++k) sum[k] = 0;
        for (int i = 0; i < p.inputs; ++i) {
          const S8ResizeTap ty = yt[i][y], tx = xt[i][x];
          body_resize_sum_accumulate(in[i].at(ty.i0, tx.i0) + c0, in[i].at(ty.i0, tx.i1) + c0,
                                     in[i].at(ty.i1, tx.i0) + c0, in[i].at(ty.i1, tx.i1) + c0, ty,
                                     tx, p.in_zero_point[i], p.multiplier[i], sum, cn);
        }
        body_resize_sum_finish(sum, p.rshift, p.out_zero_point, o + c0, cn);
      }
    }
  }
}

inline void body_add_rows(const S8View& a, const S8View& b, const S8View& out, const S8AddParams& p,
                          int row_begin, int row_end) {
  for (int y = row_begin; y < row_end; ++y) {
    for (int x = 0; x < out.w; ++x) body_add_pixel(a.at(y, x), b.at(y, x), p, out.at(y, x), out.c);
  }
}

inline void body_prelu_add_rows(const S8View& a, const S8View& b, const S8View& out,
                                const S8PreluAddParams& p, int row_begin, int row_end) {
  for (int y = row_begin; y < row_end; ++y) {
    for (int x = 0; x < out.w; ++x) {
      body_prelu_add_pixel(a.at(y, x), b.at(y, x), p, out.at(y, x), out.c);
    }
  }
}

// The float islands' edges and the input normalisation. Dense views (pixel stride = channels)
// run as one flat loop per row, so narrow tensors vectorise across pixels; the arithmetic per
// element is the same either way (one IEEE division or multiply, exact conversions).
inline void body_quantize_rows(const F32View& in, float scale, std::int32_t zero_point,
                               const S8View& out, int row_begin, int row_end) {
  const bool dense =
      in.pixel_stride == std::size_t(out.c) && out.pixel_stride == std::size_t(out.c);
  for (int y = row_begin; y < row_end; ++y) {
    if (dense) {
      const float* __restrict i = in.at(y, 0);
      std::int8_t* __restrict o = out.at(y, 0);
      const int n = out.w * out.c;
      for (int k = 0; k < n; ++k) o[k] = body_quantize(i[k], scale, zero_point);
      continue;
    }
    for (int x = 0; x < out.w; ++x) {
      const float* __restrict i = in.at(y, x);
      std::int8_t* __restrict o = out.at(y, x);
      body_channels(out.c, [&](int c) { o[c] = body_quantize(i[c], scale, zero_point); });
    }
  }
}

inline void body_dequantize_rows(const S8View& in, float scale, std::int32_t zero_point,
                                 const F32View& out, int row_begin, int row_end) {
  const bool dense =
      in.pixel_stride == std::size_t(out.c) && out.pixel_stride == std::size_t(out.c);
  for (int y = row_begin; y < row_end; ++y) {
    if (dense) {
      const std::int8_t* __restrict i = in.at(y, 0);
      float* __restrict o = out.at(y, 0);
      const int n = out.w * out.c;
      for (int k = 0; k < n; ++k) o[k] = s8_dequantize(i[k], scale, zero_point);
      continue;
    }
    for (int x = 0; x < out.w; ++x) {
      const std::int8_t* __restrict i = in.at(y, x);
      float* __restrict o = out.at(y, x);
      body_channels(out.c, [&](int c) { o[c] = s8_dequantize(i[c], scale, zero_point); });
    }
  }
}

// The RGB rows are interleaved, so when the output is dense (3 bytes a pixel) the channel of
// element k is k % 3: the per-channel mean and std are read from 3-periodic tables.
inline void body_normalize_rows(const float* rgb, std::size_t rgb_row_stride, const float mean[3],
                                const float std[3], float scale, std::int32_t zero_point,
                                const S8View& out, int row_begin, int row_end) {
  for (int y = row_begin; y < row_end; ++y) {
    const float* __restrict row = rgb + static_cast<std::size_t>(y) * rgb_row_stride;
    if (out.pixel_stride == 3) {
      std::int8_t* __restrict o = out.at(y, 0);
      const int n = 3 * out.w;
      int k = 0;
      // Blocks of 48 elements (16 pixels): the channel pattern of each block is the same.
      float m48[48], s48[48];
      for (int j = 0; j < 48; ++j) {
        m48[j] = mean[j % 3];
        s48[j] = std[j % 3];
      }
      for (; k + 48 <= n; k += 48) {
        for (int j = 0; j < 48; ++j) {
          o[k + j] = body_quantize((row[k + j] - m48[j]) / s48[j], scale, zero_point);
        }
      }
      for (; k < n; ++k) {
        o[k] = body_quantize((row[k] - mean[k % 3]) / std[k % 3], scale, zero_point);
      }
      continue;
    }
    for (int x = 0; x < out.w; ++x) {
      std::int8_t* o = out.at(y, x);
      for (int c = 0; c < 3; ++c) {
        o[c] = body_quantize((row[3 * x + c] - mean[c]) / std[c], scale, zero_point);
      }
    }
  }
}

}  // namespace
}  // namespace panonav::kernels
