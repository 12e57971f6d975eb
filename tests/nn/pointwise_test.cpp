// SPDX-License-Identifier: Apache-2.0
// The pointwise reference kernels against torch's own results (tests/fixtures/nn/, made by
// make_golden.py there).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "common/npy.hpp"
#include "kernels/f32_pointwise.hpp"

namespace panonav::kernels {
namespace {

using testing::NpyArray;
using testing::read_npy;

const std::string kDir = std::string(PANONAV_FIXTURE_DIR) + "/nn/";

NpyArray<float> load(const std::string& name) {
  auto a = read_npy<float>(kDir + name + ".npy");
  EXPECT_TRUE(a.is_ok()) << a.status().to_string();
  return a.is_ok() ? std::move(a).value() : NpyArray<float>{};
}

F32View view_of(NpyArray<float>& a) {
  F32View v;
  v.data = a.data.data();
  v.h = static_cast<int>(a.dim(0));
  v.w = static_cast<int>(a.dim(1));
  v.c = static_cast<int>(a.dim(2));
  v.pixel_stride = a.dim(2);
  return v;
}

void expect_near_all(const std::vector<float>& got, const std::vector<float>& want,
                     const std::string& what) {
  ASSERT_EQ(got.size(), want.size()) << what;
  for (std::size_t i = 0; i < got.size(); ++i) {
    ASSERT_NEAR(got[i], want[i], 1e-6f * (1.0f + std::fabs(want[i]))) << what << " at " << i;
  }
}

// Runs the resize into a buffer shaped like `want`, split into two row ranges to exercise the
// row-range contract.
std::vector<float> resize(NpyArray<float>& in, const NpyArray<float>& want, ResizeMode mode,
                          float scale) {
  std::vector<float> out(want.size(), -7.0f);
  F32View vi = view_of(in);
  F32View vo{out.data(), static_cast<int>(want.dim(0)), static_cast<int>(want.dim(1)),
             static_cast<int>(want.dim(2)), want.dim(2)};
  ResizeParams p;
  p.mode = mode;
  p.scale_factor = scale;
  f32_resize_bilinear__scalar(vi, vo, p, 0, vo.h / 2);
  f32_resize_bilinear__scalar(vi, vo, p, vo.h / 2, vo.h);
  return out;
}

class TorchGolden : public ::testing::TestWithParam<std::string> {};

TEST_P(TorchGolden, BilinearHalfPixelDownAndUp) {
  const std::string tag = GetParam();
  NpyArray<float> in = load("in_" + tag);
  if (in.dim(0) >= 2) {
    NpyArray<float> down = load("down_" + tag);
    expect_near_all(resize(in, down, ResizeMode::kHalfPixel, 0.5f), down.data, "down " + tag);
  }
  NpyArray<float> up = load("up_" + tag);
  expect_near_all(resize(in, up, ResizeMode::kHalfPixel, 2.0f), up.data, "up " + tag);
}

TEST_P(TorchGolden, BilinearAlignCornersIntegerScales) {
  const std::string tag = GetParam();
  NpyArray<float> in = load("in_" + tag);
  const bool small = in.dim(0) * in.dim(1) <= 16;
  for (int s : {1, 2, 4, 16}) {
    if (s == 16 && !small) continue;  // the generator makes 16x only for small inputs
    NpyArray<float> want = load("upac" + std::to_string(s) + "_" + tag);
    expect_near_all(resize(in, want, ResizeMode::kAlignCorners, 0.0f), want.data,
                    "upac" + std::to_string(s) + " " + tag);
  }
}

TEST_P(TorchGolden, MaxPool3x3Stride2) {
  const std::string tag = GetParam();
  NpyArray<float> in = load("in_" + tag);
  NpyArray<float> want = load("maxpool_" + tag);
  std::vector<float> out(want.size());
  F32View vo{out.data(), static_cast<int>(want.dim(0)), static_cast<int>(want.dim(1)),
             static_cast<int>(want.dim(2)), want.dim(2)};
  f32_maxpool3x3s2p1__scalar(view_of(in), vo, 0, vo.h);
  EXPECT_EQ(out, want.data);  // max is exact
}

INSTANTIATE_TEST_SUITE_P(Shapes, TorchGolden,
                         ::testing::Values("8x12x5", "7x9x3", "1x4x2", "4x4x8"));

TEST(Resize, EpilogueAccumulatesScaledInputAndResidual) {
  std::vector<float> in = {1, 2, 3, 4};  // 2x2x1
  std::vector<float> out = {10, 10, 10, 10};
  std::vector<float> res = {1, 1, 1, 1};
  F32View vi{in.data(), 2, 2, 1, 1};
  F32View vo{out.data(), 2, 2, 1, 1};
  ResizeParams p;
  p.mode = ResizeMode::kAlignCorners;
  p.accumulate = true;
  p.input_scale = 0.5f;
  p.residual = res.data();
  p.residual_pixel_stride = 1;
  p.residual_scale = 2.0f;
  f32_resize_bilinear__scalar(vi, vo, p, 0, 2);
  EXPECT_EQ(out, (std::vector<float>{12.5f, 13.0f, 13.5f, 14.0f}));
}

TEST(Argmax, FirstMaximumWinsOnTies) {
  std::vector<float> v = {0, 3, 3, 1, /**/ 0, 0, 0, 0, /**/ 2, 1, 5, 5};  // 1x3 pixels, 4 ch
  F32View in{v.data(), 1, 3, 4, 4};
  std::uint8_t labels[3] = {9, 9, 9};
  f32_argmax_u8__scalar(in, labels, 0, 1);
  EXPECT_EQ(labels[0], 1);
  EXPECT_EQ(labels[1], 0);
  EXPECT_EQ(labels[2], 2);
}

TEST(Add, SlicesOfWiderTensors) {
  std::vector<float> a = {1, 100, 2, 200};  // 1x2 pixels, channel 0 of 2
  std::vector<float> b = {10, 20};
  std::vector<float> o = {0, -1, 0, -1};
  F32View va{a.data(), 1, 2, 1, 2}, vb{b.data(), 1, 2, 1, 1}, vo{o.data(), 1, 2, 1, 2};
  f32_add__scalar(va, vb, vo, 0, 1);
  EXPECT_EQ(o, (std::vector<float>{11, -1, 22, -1}));
}

}  // namespace
}  // namespace panonav::kernels
