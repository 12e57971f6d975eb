// SPDX-License-Identifier: Apache-2.0
// Test data and an independent expectation for Conv2d: a double-precision convolution that pads
// the input explicitly into a padded copy and sums in a different loop order from the
// reference, plus the magnitude sum used for the tolerance.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "kernels/f32_conv2d.hpp"

namespace panonav::kernels::testing {

// Bit pattern written around and between the views: any write outside the view shows up.
inline constexpr std::uint32_t kGuardBits = 0x7fc0beefu;  // a quiet NaN with a signature
inline float guard_value() {
  float f;
  std::memcpy(&f, &kGuardBits, sizeof f);
  return f;
}
inline bool is_guard(float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  return u == kGuardBits;
}

struct ConvCase {
  Conv2dShape shape;
  Activation activation = Activation::kNone;
  ResidualMode residual_mode = ResidualMode::kNone;
  bool bias = true;
  bool accumulate = false;
  float residual_scale = 1.0f;
  std::size_t in_extra = 0;   // in_pixel_stride - cin
  std::size_t out_extra = 0;  // out_pixel_stride - cout
  std::size_t res_extra = 0;  // residual_pixel_stride - cout

  std::string name() const {
    const Conv2dShape& s = shape;
    return std::to_string(s.in_h) + "x" + std::to_string(s.in_w) + "x" + std::to_string(s.cin) +
           " -> " + std::to_string(s.out_h) + "x" + std::to_string(s.out_w) + "x" +
           std::to_string(s.cout) + " k" + std::to_string(s.kh) + "x" + std::to_string(s.kw) +
           " s" + std::to_string(s.stride) + " p" + std::to_string(s.pad) +
           (s.padding == Padding::kCircular ? " circ" : " zero") + " act" +
           std::to_string(static_cast<int>(activation)) + " res" +
           std::to_string(static_cast<int>(residual_mode)) + (bias ? " bias" : "") +
           (accumulate ? " acc" : "") + " extra" + std::to_string(in_extra) + "/" +
           std::to_string(out_extra) + "/" + std::to_string(res_extra);
  }
};

// Output size for the case's input, kernel, stride and pad.
inline Conv2dShape make_shape(int in_h, int in_w, int cin, int cout, int k, int stride, int pad,
                              Padding padding) {
  Conv2dShape s;
  s.in_h = in_h;
  s.in_w = in_w;
  s.cin = cin;
  s.cout = cout;
  s.kh = k;
  s.kw = k;
  s.stride = stride;
  s.pad = pad;
  s.padding = padding;
  s.out_h = (in_h + 2 * pad - k) / stride + 1;
  s.out_w = (in_w + 2 * pad - k) / stride + 1;
  return s;
}

// Tensors of one case. Strided views carry NaN in the gaps between pixels (input, residual),
// so a kernel that reads outside its channels poisons its result; the output buffer has guard
// values in the gaps and in margins before and after the view.
struct ConvData {
  static constexpr std::size_t kMargin = 37;
  std::vector<float> in, weights, bias, slopes, residual;
  std::vector<float> out;  // kMargin + view + kMargin
  std::size_t in_stride = 0, out_stride = 0, res_stride = 0;

  ConvData(const ConvCase& c, std::uint32_t seed) {
    const Conv2dShape& s = c.shape;
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    const float nan = std::nanf("");
    in_stride = s.cin + c.in_extra;
    out_stride = s.cout + c.out_extra;
    res_stride = s.cout + c.res_extra;
    const std::size_t in_pixels = static_cast<std::size_t>(s.in_h) * s.in_w;
    const std::size_t out_pixels = static_cast<std::size_t>(s.out_h) * s.out_w;
    in.assign(in_pixels * in_stride, nan);
    for (std::size_t p = 0; p < in_pixels; ++p) {
      for (int ci = 0; ci < s.cin; ++ci) in[p * in_stride + ci] = u(rng);
    }
    weights.resize(static_cast<std::size_t>(s.cout) * s.kh * s.kw * s.cin);
    for (float& w : weights) w = u(rng);
    bias.resize(s.cout);
    slopes.resize(s.cout);
    for (int co = 0; co < s.cout; ++co) {
      bias[co] = u(rng);
      slopes[co] = 0.25f * u(rng);
    }
    residual.assign(out_pixels * res_stride, nan);
    for (std::size_t p = 0; p < out_pixels; ++p) {
      for (int co = 0; co < s.cout; ++co) residual[p * res_stride + co] = u(rng);
    }
    out.assign(2 * kMargin + out_pixels * out_stride, guard_value());
    for (std::size_t p = 0; p < out_pixels; ++p) {
      for (int co = 0; co < s.cout; ++co) out[kMargin + p * out_stride + co] = u(rng);
    }
  }

  float* out_view() { return out.data() + kMargin; }

  Conv2dParams params(const ConvCase& c) const {
    Conv2dParams p;
    p.shape = c.shape;
    p.weights = weights.data();
    p.bias = c.bias ? bias.data() : nullptr;
    p.activation = c.activation;
    p.prelu_slopes = c.activation == Activation::kPrelu ? slopes.data() : nullptr;
    p.residual_mode = c.residual_mode;
    return p;
  }

  Conv2dArgs args(const ConvCase& c) {
    Conv2dArgs a;
    a.in = in.data();
    a.in_pixel_stride = in_stride;
    a.out = out_view();
    a.out_pixel_stride = out_stride;
    a.accumulate = c.accumulate;
    if (c.residual_mode != ResidualMode::kNone) {
      a.residual = residual.data();
      a.residual_pixel_stride = res_stride;
    }
    a.residual_scale = c.residual_scale;
    return a;
  }
};

// The expectation, dense [out_h * out_w * cout], and a magnitude per element: the sum of the
// absolute values of every term that entered it, which bounds float rounding.
struct Expected {
  std::vector<double> value;
  std::vector<double> magnitude;
};

inline Expected naive_conv2d(const ConvCase& c, const ConvData& d) {
  const Conv2dShape& s = c.shape;
  const int ph = s.in_h + 2 * s.pad, pw = s.in_w + 2 * s.pad;
  // Explicitly padded copy: zeros, or the input wrapped around both axes.
  std::vector<double> padded(static_cast<std::size_t>(ph) * pw * s.cin, 0.0);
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
  std::vector<double> sum(n, 0.0), mag(n, 0.0);
  // Channel-outermost order: the opposite of the reference's.
  for (int ci = 0; ci < s.cin; ++ci) {
    for (int ky = 0; ky < s.kh; ++ky) {
      for (int kx = 0; kx < s.kw; ++kx) {
        for (int oy = 0; oy < s.out_h; ++oy) {
          for (int ox = 0; ox < s.out_w; ++ox) {
            const double x =
                padded[(static_cast<std::size_t>(oy * s.stride + ky) * pw + ox * s.stride + kx) *
                           s.cin +
                       ci];
            const std::size_t o = (static_cast<std::size_t>(oy) * s.out_w + ox) * s.cout;
            for (int co = 0; co < s.cout; ++co) {
              const double w =
                  d.weights[((static_cast<std::size_t>(co) * s.kh + ky) * s.kw + kx) * s.cin + ci];
              sum[o + co] += w * x;
              mag[o + co] += std::fabs(w * x);
            }
          }
        }
      }
    }
  }
  Expected e{std::vector<double>(n), std::vector<double>(n)};
  for (std::size_t p = 0; p < static_cast<std::size_t>(s.out_h) * s.out_w; ++p) {
    for (int co = 0; co < s.cout; ++co) {
      const std::size_t o = p * s.cout + co;
      double v = sum[o], m = mag[o];
      if (c.accumulate) {
        const double old = d.out[ConvData::kMargin + p * d.out_stride + co];
        v += old;
        m += std::fabs(old);
      }
      if (c.bias) {
        v += d.bias[co];
        m += std::fabs(d.bias[co]);
      }
      const double r = static_cast<double>(c.residual_scale) * d.residual[p * d.res_stride + co];
      if (c.residual_mode == ResidualMode::kBeforeActivation) {
        v += r;
        m += std::fabs(r);
      }
      if (c.activation == Activation::kRelu) {
        v = v > 0 ? v : 0;
      } else if (c.activation == Activation::kPrelu && v <= 0) {
        v *=
            d.slopes[co];  // magnitude unscaled: near zero the float side may pick the other branch
      }
      if (c.residual_mode == ResidualMode::kAfterActivation) {
        v += r;
        m += std::fabs(r);
      }
      e.value[o] = v;
      e.magnitude[o] = m;
    }
  }
  return e;
}

// Compares a strided float output with the expectation under |diff| <= 1e-5 * magnitude + 1e-6
// and checks that every float outside the view still holds the guard value. Returns the
// number of failures and reports the first few.
inline int check_output(const ConvCase& c, const ConvData& d, const std::vector<float>& out,
                        const Expected& e, const std::string& what) {
  const Conv2dShape& s = c.shape;
  int failures = 0;
  auto fail = [&](const std::string& msg) {
    if (failures++ < 5) ADD_FAILURE() << what << " [" << c.name() << "]: " << msg;
  };
  const std::size_t pixels = static_cast<std::size_t>(s.out_h) * s.out_w;
  const std::size_t view_end = ConvData::kMargin + pixels * d.out_stride;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const bool in_view = i >= ConvData::kMargin && i < view_end &&
                         (i - ConvData::kMargin) % d.out_stride < static_cast<std::size_t>(s.cout);
    if (!in_view && !is_guard(out[i])) fail("wrote outside the view at float " + std::to_string(i));
  }
  for (std::size_t p = 0; p < pixels; ++p) {
    for (int co = 0; co < s.cout; ++co) {
      const double got = out[ConvData::kMargin + p * d.out_stride + co];
      const std::size_t o = p * s.cout + co;
      const double tol = 1e-5 * e.magnitude[o] + 1e-6;
      if (!(std::fabs(got - e.value[o]) <= tol)) {
        fail("pixel " + std::to_string(p) + " channel " + std::to_string(co) + ": got " +
             std::to_string(got) + ", expected " + std::to_string(e.value[o]) + " (tol " +
             std::to_string(tol) + ")");
      }
    }
  }
  return failures;
}

}  // namespace panonav::kernels::testing
