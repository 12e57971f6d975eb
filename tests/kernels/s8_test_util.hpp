// SPDX-License-Identifier: Apache-2.0
// Test data and independent expectations for the int8 kernels: random cases with realistic
// requantisation factors, a naive int64 convolution over an explicitly padded copy (filled
// with the input zero point, or wrapped) in a different loop order from the reference, and a
// rounding written as floor division plus a remainder test in __int128, not the reference's
// sign-magnitude form.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "kernels/f32_conv2d.hpp"
#include "kernels/s8_conv2d.hpp"
#include "kernels/s8_requant.hpp"

namespace panonav::kernels::testing {

// round(p / 2^n), ties away from zero, from floor division and the remainder.
inline std::int64_t round_div_pow2(__int128 p, int n) {
  const __int128 d = static_cast<__int128>(1) << n;
  __int128 q = p / d;
  __int128 r = p % d;
  if (r < 0) {  // C++ division truncates: make it floor division
    q -= 1;
    r += d;
  }
  if (2 * r > d || (2 * r == d && p > 0))
    q += 1;  // at a tie floor is already away from 0 for p < 0
  return static_cast<std::int64_t>(q);
}

inline std::int8_t clamp8(std::int64_t v, std::int32_t lo, std::int32_t hi) {
  return static_cast<std::int8_t>(v < lo ? lo : v > hi ? hi : v);
}

struct S8Case {
  Conv2dShape shape;
  Activation activation = Activation::kNone;
  std::int32_t in_zp = 0, out_zp = 0;
  std::int32_t qmin = -128, qmax = 127;
  bool bias = true;
  std::size_t in_extra = 0, out_extra = 0;
  // Special fills: 0 random; 1 all weights +127, inputs +127; 2 weights -128, inputs -128;
  // 3 weights alternating +127/-128, inputs alternating -128/+127.
  int fill = 0;
  double gain = 1.0;  // scales the requantisation factor (large: saturate)

  std::string name() const {
    const Conv2dShape& s = shape;
    return std::to_string(s.in_h) + "x" + std::to_string(s.in_w) + "x" + std::to_string(s.cin) +
           "->" + std::to_string(s.cout) + " k" + std::to_string(s.kh) + " s" +
           std::to_string(s.stride) + " p" + std::to_string(s.pad) +
           (s.padding == Padding::kCircular ? " circ" : " zero") + " act" +
           std::to_string(static_cast<int>(activation)) + " zp" + std::to_string(in_zp) + "/" +
           std::to_string(out_zp) + " fill" + std::to_string(fill);
  }
};

inline Conv2dShape s8_shape(int in_h, int in_w, int cin, int cout, int k, int stride, int pad,
                            Padding padding) {
  Conv2dShape s;
  s.in_h = in_h;
  s.in_w = in_w;
  s.cin = cin;
  s.cout = cout;
  s.kh = s.kw = k;
  s.stride = stride;
  s.pad = pad;
  s.padding = padding;
  s.out_h = (in_h + 2 * pad - k) / stride + 1;
  s.out_w = (in_w + 2 * pad - k) / stride + 1;
  return s;
}

// Tensors of one case. Gaps between strided input pixels hold random bytes (a kernel that
// reads them computes something else); the output buffer has guard bytes around and between
// the pixels, checked after each run.
struct S8Data {
  static constexpr std::size_t kMargin = 29;
  static constexpr std::int8_t kGuard = 0x5b;
  std::vector<std::int8_t> in, weights, out;
  std::vector<std::int32_t> bias, mult, shift, neg_mult, neg_shift;
  std::size_t in_stride = 0, out_stride = 0;

  S8Data(const S8Case& c, std::uint32_t seed) {
    const Conv2dShape& s = c.shape;
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> byte(-128, 127);
    in_stride = s.cin + c.in_extra;
    out_stride = s.cout + c.out_extra;
    const std::size_t in_pixels = static_cast<std::size_t>(s.in_h) * s.in_w;
    in.resize(in_pixels * in_stride);
    for (std::size_t i = 0; i < in.size(); ++i) {
      const bool alt = (i % 2) == 0;
      in[i] = static_cast<std::int8_t>(c.fill == 1   ? 127
                                       : c.fill == 2 ? -128
                                       : c.fill == 3 ? (alt ? -128 : 127)
                                                     : byte(rng));
    }
    const std::size_t k = static_cast<std::size_t>(s.kh) * s.kw * s.cin;
    weights.resize(static_cast<std::size_t>(s.cout) * k);
    for (std::size_t i = 0; i < weights.size(); ++i) {
      const bool alt = (i % 3) == 0;
      weights[i] = static_cast<std::int8_t>(c.fill == 1   ? 127
                                            : c.fill == 2 ? -128
                                            : c.fill == 3 ? (alt ? 127 : -128)
                                                          : byte(rng) / (i % 7 == 0 ? 1 : 2));
    }
    // Factors that spread outputs over the int8 range for random data (std of acc about
    // sqrt(k) * 74 * 74 / 2), times the case's gain, clipped below 1.
    std::uniform_real_distribution<double> spread(0.5, 2.0), slope(-0.6, 1.3);
    std::uniform_int_distribution<int> bias_dist(-20000, 20000);
    for (int co = 0; co < s.cout; ++co) {
      bias.push_back(bias_dist(rng));
      double real = c.gain * spread(rng) * 40.0 / (std::sqrt(static_cast<double>(k)) * 2700.0);
      if (real >= 0.999) real = 0.999;
      const S8Multiplier m = *s8_conv_multiplier(real);
      mult.push_back(m.multiplier);
      shift.push_back(m.rshift);
      double neg = real * slope(rng);
      if (co % 5 == 4) neg = 0.0;  // a zero slope
      if (neg >= 0.999) neg = 0.999;
      const S8Multiplier n = *s8_conv_multiplier(neg);
      neg_mult.push_back(n.multiplier);
      neg_shift.push_back(n.rshift);
    }
    out.assign(2 * kMargin + static_cast<std::size_t>(s.out_h) * s.out_w * out_stride, kGuard);
  }

  std::int8_t* out_view() { return out.data() + kMargin; }

  S8Conv2dParams params(const S8Case& c) const {
    S8Conv2dParams p;
    p.shape = c.shape;
    p.weights = weights.data();
    p.bias = c.bias ? bias.data() : nullptr;
    p.in_zero_point = c.in_zp;
    p.activation = c.activation;
    p.requant.multiplier = mult.data();
    p.requant.rshift = shift.data();
    if (c.activation == Activation::kPrelu) {
      p.requant.neg_multiplier = neg_mult.data();
      p.requant.neg_rshift = neg_shift.data();
    }
    p.requant.zero_point = c.out_zp;
    p.requant.qmin = c.qmin;
    p.requant.qmax = c.qmax;
    return p;
  }

  S8Conv2dArgs args() {
    S8Conv2dArgs a;
    a.in = in.data();
    a.in_pixel_stride = in_stride;
    a.out = out_view();
    a.out_pixel_stride = out_stride;
    return a;
  }
};

// The independent expectation, dense [out_h * out_w * cout].
inline std::vector<std::int8_t> naive_s8_conv2d(const S8Case& c, const S8Data& d) {
  const Conv2dShape& s = c.shape;
  const int ph = s.in_h + 2 * s.pad, pw = s.in_w + 2 * s.pad;
  std::vector<std::int32_t> padded(static_cast<std::size_t>(ph) * pw * s.cin, c.in_zp);
  for (int y = 0; y < ph; ++y) {
    for (int x = 0; x < pw; ++x) {
      int sy = y - s.pad, sx = x - s.pad;
      if (s.padding == Padding::kCircular) {
        sy = ((sy % s.in_h) + s.in_h) % s.in_h;
        sx = ((sx % s.in_w) + s.in_w) % s.in_w;
      } else if (sy < 0 || sy >= s.in_h || sx < 0 || sx >= s.in_w) {
        continue;
      }
      for (int ci = 0; ci < s.cin; ++ci) {
        padded[(static_cast<std::size_t>(y) * pw + x) * s.cin + ci] =
            d.in[(static_cast<std::size_t>(sy) * s.in_w + sx) * d.in_stride + ci];
      }
    }
  }
  const std::size_t n = static_cast<std::size_t>(s.out_h) * s.out_w * s.cout;
  std::vector<std::int64_t> acc(n, 0);
  for (int ci = 0; ci < s.cin; ++ci) {
    for (int ky = 0; ky < s.kh; ++ky) {
      for (int kx = 0; kx < s.kw; ++kx) {
        for (int oy = 0; oy < s.out_h; ++oy) {
          for (int ox = 0; ox < s.out_w; ++ox) {
            const std::int64_t x =
                padded[(static_cast<std::size_t>(oy * s.stride + ky) * pw + ox * s.stride + kx) *
                           s.cin +
                       ci] -
                c.in_zp;
            const std::size_t o = (static_cast<std::size_t>(oy) * s.out_w + ox) * s.cout;
            for (int co = 0; co < s.cout; ++co) {
              acc[o + co] +=
                  x *
                  d.weights[((static_cast<std::size_t>(co) * s.kh + ky) * s.kw + kx) * s.cin + ci];
            }
          }
        }
      }
    }
  }
  std::vector<std::int8_t> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    const int co = static_cast<int>(i % s.cout);
    const std::int64_t a = acc[i] + (c.bias ? d.bias[co] : 0);
    const bool neg = c.activation == Activation::kPrelu && a < 0;
    const std::int64_t m = neg ? d.neg_mult[co] : d.mult[co];
    const int sh = neg ? d.neg_shift[co] : d.shift[co];
    const std::int64_t y = round_div_pow2(static_cast<__int128>(a) * m, sh) + c.out_zp;
    std::int32_t lo = c.qmin;
    if (c.activation == Activation::kRelu && c.out_zp > lo) lo = c.out_zp;
    out[i] = clamp8(y, lo, c.qmax);
  }
  return out;
}

// Compares a strided output with the dense expectation and checks every guard byte; returns
// the number of failures, reporting the first few.
inline int check_s8_output(const S8Case& c, const S8Data& d, const std::vector<std::int8_t>& out,
                           const std::vector<std::int8_t>& want, const std::string& what) {
  const Conv2dShape& s = c.shape;
  int failures = 0;
  auto fail = [&](const std::string& msg) {
    if (failures++ < 5) ADD_FAILURE() << what << " [" << c.name() << "]: " << msg;
  };
  const std::size_t pixels = static_cast<std::size_t>(s.out_h) * s.out_w;
  const std::size_t view_end = S8Data::kMargin + pixels * d.out_stride;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const bool in_view = i >= S8Data::kMargin && i < view_end &&
                         (i - S8Data::kMargin) % d.out_stride < static_cast<std::size_t>(s.cout);
    if (in_view) {
      const std::size_t p = (i - S8Data::kMargin) / d.out_stride;
      const std::size_t co = (i - S8Data::kMargin) % d.out_stride;
      if (out[i] != want[p * s.cout + co]) {
        fail("pixel " + std::to_string(p) + " channel " + std::to_string(co) + ": got " +
             std::to_string(out[i]) + ", expected " + std::to_string(want[p * s.cout + co]));
      }
    } else if (out[i] != S8Data::kGuard) {
      fail("wrote outside the view at byte " + std::to_string(i));
    }
  }
  return failures;
}

}  // namespace panonav::kernels::testing
