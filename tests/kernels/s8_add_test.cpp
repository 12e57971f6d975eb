// SPDX-License-Identifier: Apache-2.0
// The int8 add against an independent expectation (rational rounding in __int128) over
// random zero points, residual and learned-scalar factors, slices and aliasing.
#include "kernels/s8_add.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "kernels/s8_requant.hpp"
#include "s8_test_util.hpp"

namespace panonav::kernels {
namespace {

TEST(S8Add, MatchesIndependentRescaleAddRound) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> byte(-128, 127);
  std::uniform_real_distribution<double> real(-1.5, 1.5);
  for (int i = 0; i < 40; ++i) {
    const int h = 3, w = 5, c = 1 + i % 9;
    const std::size_t stride = c + i % 3;
    std::vector<std::int8_t> a(h * w * stride), b(h * w * stride), out(h * w * stride, 0x11);
    for (auto& v : a) v = static_cast<std::int8_t>(byte(rng));
    for (auto& v : b) v = static_cast<std::int8_t>(byte(rng));
    S8AddParams p;
    p.a_zero_point = byte(rng);
    p.b_zero_point = byte(rng);
    p.out_zero_point = byte(rng);
    const double ra = i % 4 == 0 ? 1.0 : real(rng), rb = real(rng);  // rb < 0: a negative alpha
    const S8AddMultipliers m = *s8_add_multipliers(ra, rb);
    p.a_multiplier = m.a_multiplier;
    p.b_multiplier = m.b_multiplier;
    p.rshift = m.rshift;
    if (i % 5 == 1) p.qmin = p.out_zero_point;  // a fused ReLU
    const bool alias = i % 6 == 2;
    std::vector<std::int8_t> a0 = a;
    S8View va{a.data(), h, w, c, stride}, vb{b.data(), h, w, c, stride};
    S8View vo{alias ? a.data() : out.data(), h, w, c, stride};
    s8_add__scalar(va, vb, vo, p, 0, h);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        for (int ch = 0; ch < c; ++ch) {
          const std::size_t o = (static_cast<std::size_t>(y) * w + x) * stride + ch;
          const __int128 sum = static_cast<__int128>(a0[o] - p.a_zero_point) * p.a_multiplier +
                               static_cast<__int128>(b[o] - p.b_zero_point) * p.b_multiplier;
          const std::int8_t want = testing::clamp8(
              testing::round_div_pow2(sum, p.rshift) + p.out_zero_point, p.qmin, p.qmax);
          ASSERT_EQ(vo.data[o], want) << "case " << i << " at " << o;
        }
      }
    }
    if (!alias) {
      for (std::size_t o = 0; o < out.size(); ++o) {
        if (static_cast<int>(o % stride) >= c) {
          EXPECT_EQ(out[o], 0x11) << "gap written";
        }
      }
    }
  }
}

TEST(S8Add, HandWorkedResidualAdd) {
  // a = 10 (zp 0, s 0.5 -> 5.0), b = -4 (zp 2, s 0.25 -> -1.5), out s 1.0 zp 1: 3.5 -> 4 + 1.
  std::int8_t a = 10, b = -4, o = 0;
  const S8AddMultipliers m = *s8_add_multipliers(0.5, 0.25);
  S8AddParams p;
  p.b_zero_point = 2;
  p.out_zero_point = 1;
  p.a_multiplier = m.a_multiplier;
  p.b_multiplier = m.b_multiplier;
  p.rshift = m.rshift;
  s8_add__scalar({&a, 1, 1, 1, 1}, {&b, 1, 1, 1, 1}, {&o, 1, 1, 1, 1}, p, 0, 1);
  EXPECT_EQ(o, 5);
}

}  // namespace
}  // namespace panonav::kernels
