// SPDX-License-Identifier: Apache-2.0
// The int8 pointwise operators' fast variants (every one this CPU runs) against the references
// of s8_pointwise_test.cpp: the same bits on the shapes and views the engine uses.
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
