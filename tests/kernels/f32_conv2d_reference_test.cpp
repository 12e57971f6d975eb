// SPDX-License-Identifier: Apache-2.0
// The reference against an independent double-precision convolution.
#include <gtest/gtest.h>

#include <utility>
#include <vector>

#include "conv2d_test_util.hpp"
#include "kernels/f32_conv2d.hpp"

namespace panonav::kernels {
namespace {

using testing::check_output;
using testing::ConvCase;
using testing::ConvData;
using testing::make_shape;
using testing::naive_conv2d;

void run_reference(const ConvCase& c, std::uint32_t seed) {
  ConvData d(c, seed);
  const testing::Expected e = naive_conv2d(c, d);
  const Conv2dParams params = d.params(c);
  // Two row ranges: computing a split of the rows must equal computing them all.
  const int split = c.shape.out_h / 2;
  f32_conv2d__scalar(params, d.args(c), 0, split);
  f32_conv2d__scalar(params, d.args(c), split, c.shape.out_h);
  EXPECT_EQ(check_output(c, d, d.out, e, "reference"), 0);
}

TEST(F32Conv2dReference, ShapesAndPaddings) {
  struct Geometry {
    int k, stride, pad;
  };
  const Geometry geometries[] = {{1, 1, 0}, {1, 2, 0}, {3, 1, 1}, {3, 2, 1},
                                 {3, 1, 0}, {7, 2, 3}, {5, 1, 2}, {3, 1, 2}};
  std::uint32_t seed = 1;
  for (const Padding padding : {Padding::kZero, Padding::kCircular}) {
    for (const Geometry& g : geometries) {
      for (const int h : {1, 4, 7}) {
        for (const int w : {1, 5, 8}) {
          if (h + 2 * g.pad < g.k || w + 2 * g.pad < g.k) continue;
          for (const auto& [cin, cout] : {std::pair{1, 1}, std::pair{3, 5}, std::pair{8, 3}}) {
            ConvCase c;
            c.shape = make_shape(h, w, cin, cout, g.k, g.stride, g.pad, padding);
            run_reference(c, seed++);
          }
        }
      }
    }
  }
}

// A pad larger than the axis wraps circularly more than once (torch would refuse it; the
// contract defines it).
TEST(F32Conv2dReference, CircularPadBeyondTheAxis) {
  ConvCase c;
  c.shape = make_shape(2, 3, 2, 3, 7, 1, 3, Padding::kCircular);
  run_reference(c, 7);
  c.shape = make_shape(1, 1, 4, 2, 3, 1, 1, Padding::kCircular);
  run_reference(c, 8);
}

TEST(F32Conv2dReference, EveryEpilogue) {
  std::uint32_t seed = 100;
  for (const Activation act : {Activation::kNone, Activation::kRelu, Activation::kPrelu}) {
    for (const ResidualMode res :
         {ResidualMode::kNone, ResidualMode::kBeforeActivation, ResidualMode::kAfterActivation}) {
      for (const bool accumulate : {false, true}) {
        for (const bool bias : {false, true}) {
          ConvCase c;
          c.shape = make_shape(5, 6, 4, 7, 3, 1, 1, Padding::kCircular);
          c.activation = act;
          c.residual_mode = res;
          c.accumulate = accumulate;
          c.bias = bias;
          c.residual_scale = 0.75f;
          run_reference(c, seed++);
        }
      }
    }
  }
}

TEST(F32Conv2dReference, ChannelSlices) {
  ConvCase c;
  c.shape = make_shape(4, 5, 3, 6, 3, 2, 1, Padding::kZero);
  c.in_extra = 5;
  c.out_extra = 3;
  c.res_extra = 2;
  c.residual_mode = ResidualMode::kAfterActivation;
  c.activation = Activation::kRelu;
  run_reference(c, 200);
}

}  // namespace
}  // namespace panonav::kernels
