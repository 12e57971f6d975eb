// SPDX-License-Identifier: Apache-2.0
// The int8 reference convolution against the independent naive one (explicit padding with the
// zero point or by wrapping, another loop order, another rounding formulation).
#include <gtest/gtest.h>

#include "kernels/s8_conv2d.hpp"
#include "s8_test_util.hpp"

namespace panonav::kernels {
namespace {

using testing::s8_shape;
using testing::S8Case;
using testing::S8Data;

int check_reference(const S8Case& c, std::uint32_t seed) {
  S8Data d(c, seed);
  const std::vector<std::int8_t> want = testing::naive_s8_conv2d(c, d);
  s8_conv2d__scalar(d.params(c), d.args(), 0, c.shape.out_h);
  return testing::check_s8_output(c, d, d.out, want, "reference");
}

TEST(S8Conv2dReference, MatchesNaiveOverKernelsPaddingsAndZeroPoints) {
  struct G {
    int k, stride, pad;
    Padding padding;
  };
  const G geometries[] = {{1, 1, 0, Padding::kZero},     {1, 2, 0, Padding::kZero},
                          {3, 1, 1, Padding::kZero},     {3, 1, 1, Padding::kCircular},
                          {3, 2, 1, Padding::kCircular}, {7, 2, 3, Padding::kZero},
                          {7, 1, 3, Padding::kCircular}, {3, 1, 4, Padding::kCircular}};
  int i = 0, failures = 0;
  for (const G& g : geometries) {
    for (const int cin : {1, 3, 8}) {
      S8Case c;
      c.shape = s8_shape(4 + i % 3, 5 + i % 4, cin, 3 + i % 5, g.k, g.stride, g.pad, g.padding);
      c.activation = static_cast<Activation>(i % 3);
      c.in_zp = (i * 37) % 256 - 128;
      c.out_zp = (i * 53) % 200 - 100;
      c.bias = i % 4 != 3;
      c.in_extra = i % 3;
      c.out_extra = (i / 2) % 3;
      failures += check_reference(c, 100 + i);
      ++i;
    }
  }
  EXPECT_EQ(failures, 0);
}

// Circular padding wraps both axes: the top row's upper neighbour is the bottom row.
TEST(S8Conv2dReference, CircularPaddingWrapsBothAxes) {
  S8Case c;
  c.shape = s8_shape(3, 4, 1, 1, 3, 1, 1, Padding::kCircular);
  S8Data d(c, 1);
  for (std::size_t i = 0; i < d.in.size(); ++i) d.in[i] = static_cast<std::int8_t>(i);  // 0..11
  std::fill(d.weights.begin(), d.weights.end(), 0);
  d.weights[1] = 1;  // ky = 0, kx = 1: the pixel straight above
  d.mult[0] = 1 << 30;
  d.shift[0] = 31;  // factor 0.5
  c.bias = false;
  s8_conv2d__scalar(d.params(c), d.args(), 0, 3);
  // Output (0, x) sees input (2, x) = 8 + x, times 0.5, rounded half away.
  EXPECT_EQ(d.out_view()[0], 4);
  EXPECT_EQ(d.out_view()[1], 5);   // 4.5 -> 5
  EXPECT_EQ(d.out_view()[4], 0);   // (1, 0) sees (0, 0) = 0
  EXPECT_EQ(d.out_view()[11], 4);  // (2, 3) sees (1, 3) = 7 -> 3.5 -> 4
}

TEST(S8Conv2dReference, RangeCheckRejectsPossibleOverflow) {
  S8Case c;
  c.shape = s8_shape(1, 1, 65794, 1, 1, 1, 0, Padding::kZero);  // 65794 * 32640 > 2^31 - 1
  std::vector<std::int8_t> w(65794, 1);
  S8Conv2dParams p;
  p.shape = c.shape;
  p.weights = w.data();
  EXPECT_FALSE(s8_conv2d_check_range(p).is_ok());
  p.shape = s8_shape(1, 1, 65793, 1, 1, 1, 0, Padding::kZero);
  EXPECT_TRUE(s8_conv2d_check_range(p).is_ok());
}

}  // namespace
}  // namespace panonav::kernels
