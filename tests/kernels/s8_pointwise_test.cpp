// SPDX-License-Identifier: Apache-2.0
// The int8 pointwise references (s8_pointwise.hpp) against independent computations: the fp32
// kernels on dequantised values, exact rational arithmetic in double, and hand-worked cases.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "kernels/f32_pointwise.hpp"
#include "kernels/s8_pointwise.hpp"
#include "kernels/s8_pointwise_util.hpp"
#include "kernels/s8_requant.hpp"

namespace panonav::kernels {
namespace {

using namespace testing;  // NOLINT: the shared tensors and rounding helpers

TEST(S8MaxPool, EqualsQuantisedFp32MaxPool) {
  std::mt19937 rng(1);
  S8Tensor in(9, 14, 5);
  fill(in, rng);
  const float s = 0.05f;
  const int z = -7;
  S8Tensor out(5, 7, 5);
  s8_maxpool3x3s2p1__scalar(in.view, out.view, 0, 5);
  F32Tensor fin = dequantized(in, s, z);
  F32Tensor fout(5, 7, 5);
  f32_maxpool3x3s2p1__scalar(fin.view, fout.view, 0, 5);
  for (std::size_t i = 0; i < out.data.size(); ++i) {
    ASSERT_EQ(out.data[i], s8_quantize(fout.data[i], s, z)) << i;
  }
}

TEST(S8Argmax, FirstMaximumLikeFp32OnDequantisedValues) {
  std::mt19937 rng(2);
  S8Tensor in(4, 6, 7);
  std::uniform_int_distribution<int> d(-3, 3);  // many ties
  for (auto& v : in.data) v = static_cast<std::int8_t>(d(rng));
  std::vector<std::uint8_t> a(24), b(24);
  s8_argmax_u8__scalar(in.view, a.data(), 0, 4);
  F32Tensor f = dequantized(in, 0.3f, -2);
  f32_argmax_u8__scalar(f.view, b.data(), 0, 4);
  EXPECT_EQ(a, b);
}

TEST(S8Normalize, QuantisesTheFp32Normalisation) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> d(0.0f, 1.0f);
  const int h = 3, w = 5;
  std::vector<float> rgb(static_cast<std::size_t>(h) * w * 3 + 6);  // row stride w*3+2
  for (auto& v : rgb) v = d(rng);
  const float mean[3] = {0.485f, 0.456f, 0.406f};
  const float stdv[3] = {0.229f, 0.224f, 0.225f};
  S8Tensor out(h, w, 3);
  s8_normalize_rgb__scalar(rgb.data(), w * 3 + 2, mean, stdv, 0.019f, -5, out.view, 0, h);
  F32Tensor f(h, w, 3);
  f32_normalize_rgb__scalar(rgb.data(), w * 3 + 2, mean, stdv, f.view, 0, h);
  for (std::size_t i = 0; i < out.data.size(); ++i) {
    ASSERT_EQ(out.data[i], s8_quantize(f.data[i], 0.019f, -5));
  }
}

// The quantise kernel's inlined rounding equals s8_quantize everywhere: ties, the saturation
// edges, huge values, infinities and NaN, and a sweep of random values.
TEST(S8QuantizeDequantize, KernelEqualsS8Quantize) {
  std::vector<float> xs = {0.0f,
                           -0.0f,
                           0.5f,
                           -0.5f,
                           1.5f,
                           -1.5f,
                           2.5f,
                           -2.5f,
                           127.5f,
                           -128.5f,
                           0.49999997f,
                           -0.49999997f,
                           1e30f,
                           -1e30f,
                           1023.5f,
                           -1024.5f,
                           std::numeric_limits<float>::infinity(),
                           -std::numeric_limits<float>::infinity(),
                           std::numeric_limits<float>::quiet_NaN()};
  std::mt19937 rng(8);
  std::uniform_real_distribution<float> d(-400.0f, 400.0f);
  for (int i = 0; i < 20000; ++i) xs.push_back(d(rng));
  for (int i = -600; i <= 600; ++i) xs.push_back(0.5f * static_cast<float>(i));  // every tie
  for (const float scale : {1.0f, 0.037f, 3.5f}) {
    for (const int z : {-128, -3, 0, 77, 127}) {
      F32Tensor f(1, static_cast<int>(xs.size()), 1);
      f.data = xs;
      f.view.data = f.data.data();
      S8Tensor q(1, static_cast<int>(xs.size()), 1);
      s8_quantize_f32__scalar(f.view, scale, z, q.view, 0, 1);
      for (std::size_t i = 0; i < xs.size(); ++i) {
        ASSERT_EQ(q.data[i], s8_quantize(xs[i], scale, z)) << xs[i] << " " << scale << " " << z;
      }
    }
  }
}

TEST(S8QuantizeDequantize, RoundTripsEveryInt8) {
  S8Tensor q(1, 256, 1);
  for (int i = 0; i < 256; ++i)
    q.data[static_cast<std::size_t>(i)] = static_cast<std::int8_t>(i - 128);
  F32Tensor f(1, 256, 1);
  s8_dequantize_f32__scalar(q.view, 0.0371f, 11, f.view, 0, 1);
  S8Tensor back(1, 256, 1);
  s8_quantize_f32__scalar(f.view, 0.0371f, 11, back.view, 0, 1);
  EXPECT_EQ(back.data, q.data);
  EXPECT_FLOAT_EQ(f.data[128 + 11], 0.0f);  // real 0 at the zero point
}

// 2x upsampling (half-pixel) of a 1x2 image: the source fractions are 0, 0.25, 0.75 and the
// clamp at the borders; Q11 weights are exact here, so the result is the correctly rounded
// real value: out = round((w0 (a - z) + w1 (b - z)) * s_in / s_out) + z_out.
TEST(S8Resize, HandWorkedUpsample) {
  S8Tensor in(1, 2, 1);
  in.data = {10, -20};
  in.view.data = in.data.data();
  S8Tensor out(2, 4, 1);
  S8ResizeParams p;
  ASSERT_TRUE(s8_resize_params(ResizeMode::kHalfPixel, 2.0f, 0.5f, 0, 0.25f, 3, &p).is_ok());
  s8_resize_bilinear__scalar(in.view, out.view, p, 0, 2);
  // x = 0: src 0 -> a; x = 1: src 0.25 -> 0.75a + 0.25b; x = 2: 0.25a + 0.75b; x = 3: b.
  // Real factor 2: a -> 20, 0.75*10 - 0.25*20 = 2.5 -> 5, 0.25*10 - 0.75*20 = -12.5 -> -25.
  const std::vector<std::int8_t> row = {23, 8, -22, -37};
  for (int y = 0; y < 2; ++y) {
    for (int x = 0; x < 4; ++x) EXPECT_EQ(out.data[static_cast<std::size_t>(y * 4 + x)], row[x]);
  }
}

// Random align-corners and half-pixel resizes against the fp32 kernel on dequantised values:
// within one step (the Q11 weights and the single rounding), and mostly exact.
TEST(S8Resize, WithinOneStepOfFp32) {
  std::mt19937 rng(4);
  struct Case {
    ResizeMode mode;
    float factor;
    int ih, iw, oh, ow;
  } cases[] = {{ResizeMode::kAlignCorners, 0.0f, 4, 8, 32, 64},
               {ResizeMode::kHalfPixel, 2.0f, 5, 6, 10, 12},
               {ResizeMode::kHalfPixel, 0.5f, 8, 12, 4, 6}};
  for (const Case& k : cases) {
    S8Tensor in(k.ih, k.iw, 6);
    fill(in, rng);
    const float si = 0.031f, so = 0.027f;
    const int zi = 9, zo = -4;
    S8ResizeParams p;
    ASSERT_TRUE(s8_resize_params(k.mode, k.factor, si, zi, so, zo, &p).is_ok());
    S8Tensor out(k.oh, k.ow, 6);
    s8_resize_bilinear__scalar(in.view, out.view, p, 0, k.oh);
    F32Tensor fin = dequantized(in, si, zi);
    F32Tensor fout(k.oh, k.ow, 6);
    ResizeParams rp;
    rp.mode = k.mode;
    rp.scale_factor = k.factor;
    f32_resize_bilinear__scalar(fin.view, fout.view, rp, 0, k.oh);
    std::size_t exact = 0;
    for (std::size_t i = 0; i < out.data.size(); ++i) {
      const int want = clamp8(round_away(static_cast<double>(fout.data[i]) / so) + zo);
      ASSERT_LE(std::abs(out.data[i] - want), 1) << i;
      exact += out.data[i] == want;
    }
    EXPECT_GE(static_cast<double>(exact) / static_cast<double>(out.data.size()), 0.95);
  }
}

// PReLU add against the same formula in double (real factors, one rounding): exact but for
// values within a rounding error of a tie.
TEST(S8PreluAdd, MatchesRealArithmetic) {
  std::mt19937 rng(5);
  const int c = 8;
  S8Tensor a(3, 5, c), b(3, 5, c), out(3, 5, c);
  fill(a, rng);
  fill(b, rng);
  const float sa = 0.043f, sb = 0.02f, so = 0.061f;
  const int za = -3, zb = 17, zo = 5;
  std::vector<float> slopes = {0.25f, -0.1f, 0.0f, 1.0f, 0.6f, 2.5f, 0.01f, -1.3f};
  std::vector<std::int32_t> neg(c);
  S8PreluAddParams p;
  ASSERT_TRUE(
      s8_prelu_add_params(sa, za, slopes.data(), c, sb, zb, so, zo, neg.data(), &p).is_ok());
  s8_prelu_add__scalar(a.view, b.view, out.view, p, 0, 3);
  std::size_t exact = 0;
  for (std::size_t i = 0; i < out.data.size(); ++i) {
    const std::size_t ch = i % c;
    const double da = a.data[i] - za;
    const double ra = da < 0 ? da * slopes[ch] : da;
    const double v = (ra * sa + (b.data[i] - zb) * static_cast<double>(sb)) / so;
    const int want = clamp8(round_away(v) + zo);
    ASSERT_LE(std::abs(out.data[i] - want), 1) << i;
    exact += out.data[i] == want;
  }
  EXPECT_GE(static_cast<double>(exact) / static_cast<double>(out.data.size()), 0.98);
}

TEST(S8PreluAdd, RefusesNonFiniteSlopes) {
  std::vector<float> slopes = {1.0f, std::nanf("")};
  std::vector<std::int32_t> neg(2);
  S8PreluAddParams p;
  EXPECT_FALSE(
      s8_prelu_add_params(0.1f, 0, slopes.data(), 2, 0.1f, 0, 0.1f, 0, neg.data(), &p).is_ok());
}

// A resize sum against real arithmetic on the fp32 resizes of the dequantised inputs.
TEST(S8ResizeSum, WithinOneStepOfFp32) {
  std::mt19937 rng(6);
  const int c = 16;
  S8Tensor a(4, 8, c), b(8, 16, c);
  fill(a, rng);
  fill(b, rng);
  const float scales[2] = {0.05f, 0.02f};
  const std::int32_t zps[2] = {3, -9};
  const float alphas[2] = {1.0f, -0.7f};
  S8ResizeSumParams p;
  ASSERT_TRUE(
      s8_resize_sum_params(ResizeMode::kAlignCorners, 0.0f, 2, scales, zps, alphas, 0.04f, 2, &p)
          .is_ok());
  S8Tensor out(16, 32, c);
  const S8View ins[2] = {a.view, b.view};
  s8_resize_sum__scalar(ins, out.view, p, 0, 16);
  F32Tensor fa = dequantized(a, scales[0], zps[0]), fb = dequantized(b, scales[1], zps[1]);
  F32Tensor f(16, 32, c);
  ResizeParams rp;
  rp.mode = ResizeMode::kAlignCorners;
  f32_resize_bilinear__scalar(fa.view, f.view, rp, 0, 16);
  rp.accumulate = true;
  rp.input_scale = alphas[1];
  f32_resize_bilinear__scalar(fb.view, f.view, rp, 0, 16);
  std::size_t exact = 0;
  for (std::size_t i = 0; i < out.data.size(); ++i) {
    const int want = clamp8(round_away(static_cast<double>(f.data[i]) / 0.04) + 2);
    ASSERT_LE(std::abs(out.data[i] - want), 1) << i;
    exact += out.data[i] == want;
  }
  EXPECT_GE(static_cast<double>(exact) / static_cast<double>(out.data.size()), 0.95);
}

}  // namespace
}  // namespace panonav::kernels
