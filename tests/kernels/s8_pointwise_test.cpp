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
#include "kernels/s8_requant.hpp"

namespace panonav::kernels {
namespace {

struct S8Tensor {
  std::vector<std::int8_t> data;
  S8View view;
  S8Tensor(int h, int w, int c) : data(static_cast<std::size_t>(h) * w * c) {
    view = S8View{data.data(), h, w, c, static_cast<std::size_t>(c)};
  }
};

struct F32Tensor {
  std::vector<float> data;
  F32View view;
  F32Tensor(int h, int w, int c) : data(static_cast<std::size_t>(h) * w * c) {
    view = F32View{data.data(), h, w, c, static_cast<std::size_t>(c)};
  }
};

void fill(S8Tensor& t, std::mt19937& rng) {
  std::uniform_int_distribution<int> d(-128, 127);
  for (auto& v : t.data) v = static_cast<std::int8_t>(d(rng));
}

F32Tensor dequantized(const S8Tensor& t, float s, int z) {
  F32Tensor f(t.view.h, t.view.w, t.view.c);
  for (std::size_t i = 0; i < t.data.size(); ++i) f.data[i] = s8_dequantize(t.data[i], s, z);
  return f;
}

// Half away from zero, as the scheme rounds.
long long round_away(double v) {
  return static_cast<long long>(v >= 0 ? std::floor(v + 0.5) : -std::floor(-v + 0.5));
}

int clamp8(long long v) {
  return static_cast<int>(v < -128 ? -128 : v > 127 ? 127 : v);
}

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

// Every fast variant this CPU runs gives the references' bits, for channel counts that do and
// do not fill its vectors.
TEST(S8PointwiseVariants, SameBitsAsReferences) {
  std::mt19937 rng(7);
  for (const S8PointwiseKernels& k : s8_pointwise_variants()) {
    for (int c : {1, 5, 16, 37, 64}) {
      SCOPED_TRACE(std::string(k.isa) + ", " + std::to_string(c) + " channels");
      // resize (2x half-pixel)
      S8Tensor in(5, 7, c);
      fill(in, rng);
      S8ResizeParams rp;
      ASSERT_TRUE(s8_resize_params(ResizeMode::kHalfPixel, 2.0f, 0.03f, 4, 0.02f, -6, &rp).is_ok());
      S8Tensor r1(10, 14, c), r2(10, 14, c);
      s8_resize_bilinear__scalar(in.view, r1.view, rp, 0, 10);
      std::vector<S8ResizeTap> xt(14), yt(10);
      s8_resize_taps(7, 14, rp.mode, rp.scale_factor, xt.data());
      s8_resize_taps(5, 10, rp.mode, rp.scale_factor, yt.data());
      k.resize(in.view, r2.view, rp, xt.data(), yt.data(), 0, 10);
      EXPECT_EQ(r1.data, r2.data);
      // resize sum (align corners, two inputs)
      S8Tensor in2(3, 4, c);
      fill(in2, rng);
      const float sc[2] = {0.03f, 0.07f};
      const std::int32_t zp[2] = {4, -20};
      const float al[2] = {1.0f, 0.4f};
      S8ResizeSumParams sp;
      ASSERT_TRUE(
          s8_resize_sum_params(ResizeMode::kAlignCorners, 0.0f, 2, sc, zp, al, 0.05f, 1, &sp)
              .is_ok());
      const S8View ins[2] = {in.view, in2.view};
      S8Tensor s1(10, 14, c), s2(10, 14, c);
      s8_resize_sum__scalar(ins, s1.view, sp, 0, 10);
      std::vector<S8ResizeTap> xa(14), ya(10), xb(14), yb(10);
      s8_resize_taps(7, 14, sp.mode, 0.0f, xa.data());
      s8_resize_taps(5, 10, sp.mode, 0.0f, ya.data());
      s8_resize_taps(4, 14, sp.mode, 0.0f, xb.data());
      s8_resize_taps(3, 10, sp.mode, 0.0f, yb.data());
      const S8ResizeTap* xs[2] = {xa.data(), xb.data()};
      const S8ResizeTap* ys[2] = {ya.data(), yb.data()};
      k.resize_sum(ins, s2.view, sp, xs, ys, 0, 10);
      EXPECT_EQ(s1.data, s2.data);
      // add and PReLU add
      S8Tensor a(6, 5, c), b(6, 5, c), o1(6, 5, c), o2(6, 5, c);
      fill(a, rng);
      fill(b, rng);
      S8AddParams ap;
      ap.a_zero_point = 7;
      ap.b_zero_point = -3;
      ap.a_multiplier = 1234567890;
      ap.b_multiplier = -987654321;
      ap.rshift = 33;
      ap.out_zero_point = -10;
      ap.qmin = -10;  // fused ReLU
      s8_add__scalar(a.view, b.view, o1.view, ap, 0, 6);
      k.add(a.view, b.view, o2.view, ap, 0, 6);
      EXPECT_EQ(o1.data, o2.data);
      std::vector<float> slopes(static_cast<std::size_t>(c));
      for (int i = 0; i < c; ++i) slopes[static_cast<std::size_t>(i)] = 0.1f * (i % 7) - 0.2f;
      std::vector<std::int32_t> neg(static_cast<std::size_t>(c));
      S8PreluAddParams pp;
      ASSERT_TRUE(
          s8_prelu_add_params(0.04f, -5, slopes.data(), c, 0.03f, 9, 0.05f, 3, neg.data(), &pp)
              .is_ok());
      s8_prelu_add__scalar(a.view, b.view, o1.view, pp, 0, 6);
      k.prelu_add(a.view, b.view, o2.view, pp, 0, 6);
      EXPECT_EQ(o1.data, o2.data);
    }
  }
  EXPECT_GE(s8_pointwise_variants().size(), 1u);
}

// The heads' shape: five inputs from 1/16 of the output size up to the output size itself (the
// identity taps), any channel count (full blocks and tails), random and extreme zero points,
// negative alphas, scales that saturate, and the rows split as two threads split them.
TEST(S8PointwiseVariants, ResizeSumAsTheHeads) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> scale(0.005f, 0.2f), alpha(-1.5f, 1.5f);
  std::uniform_int_distribution<int> zpd(-128, 127);
  const int oh = 16, ow = 32;
  for (const S8PointwiseKernels& k : s8_pointwise_variants()) {
    for (int c : {1, 5, 16, 17, 37, 128}) {
      for (int trial = 0; trial < 4; ++trial) {
        SCOPED_TRACE(std::string(k.isa) + ", " + std::to_string(c) + " channels, trial " +
                     std::to_string(trial));
        const int n = 5;
        std::vector<S8Tensor> ins;
        float sc[n], al[n];
        std::int32_t zp[n];
        for (int i = 0; i < n; ++i) {
          ins.emplace_back(oh >> (n - 1 - i), ow >> (n - 1 - i), c);
          fill(ins.back(), rng);
          if (trial == 3) {  // the extremes of the int32 bound: every byte -128, zero point 127
            for (auto& v : ins.back().data) v = -128;
          }
          sc[i] = scale(rng);
          al[i] = i == 0 ? 1.0f : alpha(rng);
          zp[i] = trial == 3 ? 127 : (trial == 2 ? (i % 2 ? -128 : 127) : zpd(rng));
        }
        S8ResizeSumParams sp;
        const float out_scale = trial == 1 ? 0.01f : 0.3f;  // 0.01: mostly saturated
        ASSERT_TRUE(s8_resize_sum_params(ResizeMode::kAlignCorners, 0.0f, n, sc, zp, al, out_scale,
                                         zpd(rng), &sp)
                        .is_ok());
        S8View views[n];
        std::vector<std::vector<S8ResizeTap>> xs(n), ys(n);
        const S8ResizeTap* xp[n];
        const S8ResizeTap* yp[n];
        for (int i = 0; i < n; ++i) {
          views[i] = ins[static_cast<std::size_t>(i)].view;
          xs[i].resize(ow);
          ys[i].resize(oh);
          s8_resize_taps(views[i].w, ow, sp.mode, 0.0f, xs[i].data());
          s8_resize_taps(views[i].h, oh, sp.mode, 0.0f, ys[i].data());
          xp[i] = xs[i].data();
          yp[i] = ys[i].data();
        }
        S8Tensor ref(oh, ow, c), got(oh, ow, c);
        s8_resize_sum__scalar(views, ref.view, sp, 0, oh);
        k.resize_sum(views, got.view, sp, xp, yp, 0, 7);
        k.resize_sum(views, got.view, sp, xp, yp, 7, oh);
        EXPECT_EQ(ref.data, got.data);
      }
    }
  }
}

// The adds as the engine calls them: channels of a wider tensor (FastFC writes its two halves
// into one tensor, so the pixel stride is twice the channels), in place (out = a), dense
// tensors whose channel count is or is not a multiple of 16, extreme multipliers and shifts,
// fused ReLU, and the rows split in two.
TEST(S8PointwiseVariants, AddsOnStridedAndAliasedViews) {
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> zpd(-128, 127);
  std::uniform_int_distribution<std::int32_t> md(-2147483647, 2147483647);
  for (const S8PointwiseKernels& k : s8_pointwise_variants()) {
    for (int c : {1, 4, 5, 16, 17, 32, 48, 64}) {
      for (int stride_mul : {1, 2}) {
        for (int trial = 0; trial < 3; ++trial) {
          SCOPED_TRACE(std::string(k.isa) + ", " + std::to_string(c) + " channels, stride x" +
                       std::to_string(stride_mul) + ", trial " + std::to_string(trial));
          const int h = 6, w = 7;
          const std::size_t stride = static_cast<std::size_t>(c) * stride_mul;
          auto strided = [&](std::vector<std::int8_t>& buf, int off) {
            buf.resize(static_cast<std::size_t>(h) * w * stride);
            for (auto& v : buf) v = static_cast<std::int8_t>(zpd(rng));
            return S8View{buf.data() + (stride_mul == 2 ? off : 0), h, w, c, stride};
          };
          std::vector<std::int8_t> ba, bb, bo1, bo2;
          const S8View a = strided(ba, c), b = strided(bb, 0);
          S8View o1 = strided(bo1, c), o2 = strided(bo2, c);
          bo2 = bo1;  // same bytes outside the written channels
          S8AddParams ap;
          ap.a_zero_point = zpd(rng);
          ap.b_zero_point = zpd(rng);
          ap.a_multiplier = md(rng);
          ap.b_multiplier = md(rng);
          ap.rshift = trial == 0 ? 1 : (trial == 1 ? 62 : 38);
          ap.out_zero_point = zpd(rng);
          if (trial == 2) ap.qmin = ap.out_zero_point;  // fused ReLU
          s8_add__scalar(a, b, o1, ap, 0, h);
          k.add(a, b, o2, ap, 0, 2);
          k.add(a, b, o2, ap, 2, h);
          EXPECT_EQ(bo1, bo2) << "add";
          // In place: out = a.
          std::vector<std::int8_t> in1 = ba, in2 = ba;
          S8View a1 = a, a2 = a;
          a1.data = in1.data() + (a.data - ba.data());
          a2.data = in2.data() + (a.data - ba.data());
          s8_add__scalar(a1, b, a1, ap, 0, h);
          k.add(a2, b, a2, ap, 0, h);
          EXPECT_EQ(in1, in2) << "add in place";
          std::vector<float> slopes(static_cast<std::size_t>(c));
          for (int i = 0; i < c; ++i) slopes[static_cast<std::size_t>(i)] = 0.13f * (i % 9) - 0.5f;
          std::vector<std::int32_t> neg(static_cast<std::size_t>(c));
          S8PreluAddParams pp;
          ASSERT_TRUE(s8_prelu_add_params(trial == 1 ? 0.2f : 0.01f, zpd(rng), slopes.data(), c,
                                          0.03f, zpd(rng), 0.05f, zpd(rng), neg.data(), &pp)
                          .is_ok());
          s8_prelu_add__scalar(a, b, o1, pp, 0, h);
          k.prelu_add(a, b, o2, pp, 0, 3);
          k.prelu_add(a, b, o2, pp, 3, h);
          EXPECT_EQ(bo1, bo2) << "prelu add";
          s8_prelu_add__scalar(a1, b, a1, pp, 0, h);
          k.prelu_add(a2, b, a2, pp, 0, h);
          EXPECT_EQ(in1, in2) << "prelu add in place";
        }
      }
    }
  }
}

// The islands' edges and the normalisation of every variant equal s8_quantize /
// s8_dequantize (ties, saturation, infinities, NaN), on dense tensors (the flat loop) and on
// views with a wider pixel stride, with the rows split.
TEST(S8PointwiseVariants, QuantizeDequantizeNormalizeExact) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> d(-300.0f, 300.0f);
  std::uniform_int_distribution<int> qd(-128, 127);
  const float special[] = {0.5f,
                           -0.5f,
                           2.5f,
                           -2.5f,
                           127.5f,
                           -128.5f,
                           1e30f,
                           -1e30f,
                           std::numeric_limits<float>::infinity(),
                           -std::numeric_limits<float>::infinity(),
                           std::numeric_limits<float>::quiet_NaN()};
  for (const S8PointwiseKernels& k : s8_pointwise_variants()) {
    for (int c : {1, 3, 4, 16, 19}) {
      for (int stride_mul : {1, 2}) {
        SCOPED_TRACE(std::string(k.isa) + ", " + std::to_string(c) + " channels, stride x" +
                     std::to_string(stride_mul));
        const int h = 4, w = 21;
        const std::size_t stride = static_cast<std::size_t>(c) * stride_mul;
        std::vector<float> f(static_cast<std::size_t>(h) * w * stride);
        for (std::size_t i = 0; i < f.size(); ++i) {
          f[i] = i % 7 == 0 ? special[(i / 7) % 11] : d(rng);
        }
        std::vector<std::int8_t> q(f.size());
        for (auto& v : q) v = static_cast<std::int8_t>(qd(rng));
        const F32View fv{f.data(), h, w, c, stride};
        const S8View qv{q.data(), h, w, c, stride};
        for (const float scale : {0.037f, 1.0f}) {
          std::vector<std::int8_t> q1 = q, q2 = q;
          const S8View o1{q1.data(), h, w, c, stride}, o2{q2.data(), h, w, c, stride};
          s8_quantize_f32__scalar(fv, scale, -7, o1, 0, h);
          k.quantize(fv, scale, -7, o2, 0, 1);
          k.quantize(fv, scale, -7, o2, 1, h);
          EXPECT_EQ(q1, q2) << "quantize";
          std::vector<float> f1 = f, f2 = f;
          const F32View g1{f1.data(), h, w, c, stride}, g2{f2.data(), h, w, c, stride};
          s8_dequantize_f32__scalar(qv, scale, 11, g1, 0, h);
          k.dequantize(qv, scale, 11, g2, 0, h);
          // Bytes, not floats: NaN never equals itself.
          EXPECT_EQ(0, std::memcmp(f1.data(), f2.data(), f1.size() * sizeof(float)))
              << "dequantize";
        }
      }
    }
    // Normalisation: an RGB image with a row stride, rows split.
    SCOPED_TRACE(k.isa);
    const int h = 3, w = 37;
    std::vector<float> rgb(static_cast<std::size_t>(h) * (w * 3 + 2));
    for (std::size_t i = 0; i < rgb.size(); ++i) rgb[i] = (i % 5 == 0) ? special[i % 11] : d(rng);
    const float mean[3] = {0.485f, 0.456f, 0.406f};
    const float stdv[3] = {0.229f, 0.224f, 0.225f};
    S8Tensor n1(h, w, 3), n2(h, w, 3);
    s8_normalize_rgb__scalar(rgb.data(), w * 3 + 2, mean, stdv, 0.019f, -5, n1.view, 0, h);
    k.normalize(rgb.data(), w * 3 + 2, mean, stdv, 0.019f, -5, n2.view, 0, 2);
    k.normalize(rgb.data(), w * 3 + 2, mean, stdv, 0.019f, -5, n2.view, 2, h);
    EXPECT_EQ(n1.data, n2.data);
    for (std::size_t i = 0; i < n1.data.size(); ++i) {
      const std::size_t y = i / (3 * w), xc = i % (3 * w);
      ASSERT_EQ(n1.data[i],
                s8_quantize((rgb[y * (w * 3 + 2) + xc] - mean[xc % 3]) / stdv[xc % 3], 0.019f, -5));
    }
  }
}

// Max pooling and the first-maximum argmax of every variant: odd and even input sizes (the
// padded border), channel counts up to and past one vector, and few distinct values, so that
// ties (including all -128 and all 127) are common.
TEST(S8PointwiseVariants, MaxPoolAndArgmax) {
  std::mt19937 rng(12);
  const std::int8_t values[] = {-128, -127, 0, 126, 127};
  std::uniform_int_distribution<int> pick(0, 4);
  for (const S8PointwiseKernels& k : s8_pointwise_variants()) {
    for (int c : {1, 3, 14, 16, 17, 37}) {
      for (int hw : {7, 8}) {
        SCOPED_TRACE(std::string(k.isa) + ", " + std::to_string(c) + " channels, " +
                     std::to_string(hw));
        S8Tensor in(hw, hw + 3, c);
        for (auto& v : in.data) v = values[pick(rng)];
        const int oh = (hw + 1) / 2, ow = (hw + 3 + 1) / 2;
        S8Tensor p1(oh, ow, c), p2(oh, ow, c);
        s8_maxpool3x3s2p1__scalar(in.view, p1.view, 0, oh);
        k.maxpool(in.view, p2.view, 0, 2);
        k.maxpool(in.view, p2.view, 2, oh);
        EXPECT_EQ(p1.data, p2.data) << "maxpool";
        std::vector<std::uint8_t> l1(static_cast<std::size_t>(hw) * (hw + 3)), l2(l1.size(), 99);
        s8_argmax_u8__scalar(in.view, l1.data(), 0, hw);
        k.argmax(in.view, l2.data(), 0, 3);
        k.argmax(in.view, l2.data(), 3, hw);
        EXPECT_EQ(l1, l2) << "argmax";
      }
    }
  }
}

// Exact ties, which random scales never produce: equal scales make the multiplier a power of
// two, and align-corners taps of 3 -> 9 and 5 -> 17 are quarters, so many sums end in exactly
// one half, negative ones too; the variants must round them away from zero as the reference.
TEST(S8PointwiseVariants, ResizeSumTiesAwayFromZero) {
  std::mt19937 rng(5);
  for (const S8PointwiseKernels& k : s8_pointwise_variants()) {
    for (int c : {3, 16, 20}) {
      SCOPED_TRACE(std::string(k.isa) + ", " + std::to_string(c) + " channels");
      S8Tensor in(3, 5, c);
      fill(in, rng);
      const float sc[1] = {0.1f}, al[1] = {1.0f};
      const std::int32_t zp[1] = {3};
      S8ResizeSumParams sp;
      ASSERT_TRUE(
          s8_resize_sum_params(ResizeMode::kAlignCorners, 0.0f, 1, sc, zp, al, 0.1f, -2, &sp)
              .is_ok());
      ASSERT_EQ(sp.multiplier[0], 1 << 27);
      std::vector<S8ResizeTap> xt(17), yt(9);
      s8_resize_taps(5, 17, sp.mode, 0.0f, xt.data());
      s8_resize_taps(3, 9, sp.mode, 0.0f, yt.data());
      const S8ResizeTap* xp[1] = {xt.data()};
      const S8ResizeTap* yp[1] = {yt.data()};
      S8Tensor ref(9, 17, c), got(9, 17, c);
      s8_resize_sum__scalar(&in.view, ref.view, sp, 0, 9);
      k.resize_sum(&in.view, got.view, sp, xp, yp, 0, 9);
      EXPECT_EQ(ref.data, got.data);
    }
  }
}

}  // namespace
}  // namespace panonav::kernels
