// SPDX-License-Identifier: Apache-2.0
// The rounding, requantisation, multiplier and quantisation rules against values worked out by
// hand (docs/QUANTISATION.md states each rule).
#include "kernels/s8_requant.hpp"

#include <gtest/gtest.h>

#include <cstdint>

#include "s8_test_util.hpp"

namespace panonav::kernels {
namespace {

TEST(S8Requant, RoundingRshiftTiesAwayFromZero) {
  struct Case {
    std::int64_t p;
    int n;
    std::int64_t want;
  };
  const Case cases[] = {
      {5, 1, 3},
      {-5, 1, -3},  // 2.5 -> 3, -2.5 -> -3
      {3, 1, 2},
      {-3, 1, -2},  // 1.5, -1.5
      {1, 1, 1},
      {-1, 1, -1},  // 0.5, -0.5
      {7, 2, 2},
      {-7, 2, -2},  // 1.75
      {6, 2, 2},
      {-6, 2, -2},  // 1.5
      {5, 2, 1},
      {-5, 2, -1},  // 1.25
      {0, 31, 0},
      {-1, 31, 0},
      {(std::int64_t{1} << 30), 31, 1},  // exactly 0.5 -> 1
      {(std::int64_t{1} << 30) - 1, 31, 0},
      {-(std::int64_t{1} << 30), 31, -1},
      {-(std::int64_t{1} << 30) + 1, 31, 0},
      {(std::int64_t{1} << 62) - 1, 62, 1},
      {-(std::int64_t{1} << 62) + 1, 62, -1},
      {(std::int64_t{3} << 60), 62, 1},  // 0.75
  };
  for (const Case& c : cases) {
    EXPECT_EQ(s8_rounding_rshift(c.p, c.n), c.want) << c.p << " >> " << c.n;
    EXPECT_EQ(testing::round_div_pow2(c.p, c.n), c.want) << "independent form: " << c.p;
  }
}

TEST(S8Requant, RequantizeZeroPointClampReluPrelu) {
  const std::int32_t mult[] = {std::int32_t{1} << 30};  // 0.5 with shift 31
  const std::int32_t shift[] = {31};
  const std::int32_t nmult[] = {-(std::int32_t{1} << 30)};  // slope -0.5 -> factor -0.25 @ 32
  const std::int32_t nshift[] = {32};
  S8Requant rq;
  rq.multiplier = mult;
  rq.rshift = shift;
  rq.neg_multiplier = nmult;
  rq.neg_rshift = nshift;
  rq.zero_point = -10;
  EXPECT_EQ(s8_requantize(7, rq, Activation::kNone, 0), -10 + 4);   // 3.5 -> 4
  EXPECT_EQ(s8_requantize(-7, rq, Activation::kNone, 0), -10 - 4);  // -3.5 -> -4
  EXPECT_EQ(s8_requantize(1000, rq, Activation::kNone, 0), 127);
  EXPECT_EQ(s8_requantize(-1000, rq, Activation::kNone, 0), -128);
  EXPECT_EQ(s8_requantize(-7, rq, Activation::kRelu, 0), -10);  // clipped at the zero point
  EXPECT_EQ(s8_requantize(7, rq, Activation::kRelu, 0), -6);
  EXPECT_EQ(s8_requantize(-6, rq, Activation::kPrelu, 0), -10 + 2);   // -6 * -0.25 = 1.5 -> 2
  EXPECT_EQ(s8_requantize(-10, rq, Activation::kPrelu, 0), -10 + 3);  // 2.5 -> 3
  EXPECT_EQ(s8_requantize(7, rq, Activation::kPrelu, 0), -6);
  rq.qmax = 0;
  EXPECT_EQ(s8_requantize(1000, rq, Activation::kNone, 0), 0);
}

TEST(S8Requant, ConvMultiplierFromRealFactor) {
  auto m = [](double r) { return *s8_conv_multiplier(r); };
  EXPECT_EQ(m(0.5).multiplier, 1 << 30);
  EXPECT_EQ(m(0.5).rshift, 31);
  EXPECT_EQ(m(0.75).multiplier, 1610612736);  // 0.75 * 2^31
  EXPECT_EQ(m(0.75).rshift, 31);
  EXPECT_EQ(m(-0.25).multiplier, -(1 << 30));
  EXPECT_EQ(m(-0.25).rshift, 32);
  EXPECT_EQ(m(0.0).multiplier, 0);
  EXPECT_EQ(m(0x1p-33).multiplier, 0);  // below 2^-32: flushed
  EXPECT_EQ(m(0x1p-32).multiplier, 1 << 30);
  EXPECT_EQ(m(0x1p-32).rshift, 62);
  // 1/3: mantissa 2/3 * 2^31 = 1431655765.33 -> 1431655765, e = -1.
  EXPECT_EQ(m(1.0 / 3.0).multiplier, 1431655765);
  EXPECT_EQ(m(1.0 / 3.0).rshift, 32);
  // A mantissa that rounds up to 2^31 moves to the next exponent.
  EXPECT_EQ(m(0.5 - 0x1p-40).multiplier, 1 << 30);
  EXPECT_EQ(m(0.5 - 0x1p-40).rshift, 31);
  EXPECT_FALSE(s8_conv_multiplier(1.0).is_ok());
  EXPECT_FALSE(s8_conv_multiplier(1.0 - 0x1p-40).is_ok());  // rounds to 1
  EXPECT_FALSE(s8_conv_multiplier(-1.5).is_ok());
}

TEST(S8Requant, AddMultipliersShareOneShift) {
  const S8AddMultipliers a = *s8_add_multipliers(0.5, 0.25);
  EXPECT_EQ(a.rshift, 31);
  EXPECT_EQ(a.a_multiplier, 1 << 30);
  EXPECT_EQ(a.b_multiplier, 1 << 29);
  const S8AddMultipliers b = *s8_add_multipliers(-0.1, 3.0);  // alpha < 0 on a, b dominant
  EXPECT_EQ(b.rshift, 29);
  EXPECT_EQ(b.b_multiplier, 3 << 29);
  EXPECT_EQ(b.a_multiplier, -53687091);  // 0.1 * 2^29 = 53687091.2
  EXPECT_FALSE(s8_add_multipliers(0x1p31, 0.0).is_ok());
}

TEST(S8Requant, QuantizeRoundsHalfAwayAndSaturates) {
  EXPECT_EQ(s8_quantize(0.5f, 1.0f, 0), 1);
  EXPECT_EQ(s8_quantize(-0.5f, 1.0f, 0), -1);
  EXPECT_EQ(s8_quantize(2.5f, 1.0f, 0), 3);
  EXPECT_EQ(s8_quantize(0.49999997f, 1.0f, 0), 0);  // floor(x + 0.5) in float would say 1
  EXPECT_EQ(s8_quantize(1.0f, 0.25f, -3), 1);
  EXPECT_EQ(s8_quantize(1e9f, 0.1f, 0), 127);
  EXPECT_EQ(s8_quantize(-1e9f, 0.1f, 5), -128);
  EXPECT_EQ(s8_dequantize(1, 0.25f, -3), 1.0f);
}

}  // namespace
}  // namespace panonav::kernels
