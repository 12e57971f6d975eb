// SPDX-License-Identifier: Apache-2.0
// Against torch: tests/fixtures/fft/make_golden.py stores torch.fft.rfft2 and irfft2 results
// (computed in float64) for a few sizes with 3 channels.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "common/npy.hpp"
#include "rfft2_harness.hpp"

namespace panonav::fft::testing {
namespace {

using panonav::testing::NpyArray;
using panonav::testing::read_npy;

const std::string kDir = PANONAV_FIXTURE_DIR "/fft/";

NpyArray<float> load(const std::string& name) {
  auto r = read_npy<float>(kDir + name);
  EXPECT_TRUE(r.is_ok()) << r.status().to_string();
  return r.is_ok() ? std::move(r).value() : NpyArray<float>{};
}

SliceTensor tensor_from(const NpyArray<float>& a) {
  SliceTensor t(static_cast<int>(a.dim(0)), static_cast<int>(a.dim(1)), static_cast<int>(a.dim(2)));
  t.data = a.data;
  return t;
}

ErrorStats compare(const SliceTensor& got, const NpyArray<float>& want) {
  ErrorStats e;
  for (std::size_t i = 0; i < want.data.size(); ++i) {
    e.scale = std::max(e.scale, std::abs(static_cast<double>(want.data[i])));
    e.max_err = std::max(e.max_err, std::abs(static_cast<double>(got.data[i]) - want.data[i]));
  }
  return e;
}

class Rfft2Golden : public ::testing::TestWithParam<Size> {
 protected:
  std::string tag() const {
    return std::to_string(GetParam().h) + "x" + std::to_string(GetParam().w);
  }
};

TEST_P(Rfft2Golden, ForwardMatchesTorchRfft2) {
  const auto [h, w] = GetParam();
  const NpyArray<float> in = load("rfft2_" + tag() + "_in.npy");
  const NpyArray<float> want = load("rfft2_" + tag() + "_out.npy");
  ASSERT_EQ(in.shape, (std::vector<std::size_t>{std::size_t(h), std::size_t(w), 3}));
  ASSERT_EQ(want.shape,
            (std::vector<std::size_t>{std::size_t(h), std::size_t(2 * (w / 2 + 1)), 3}));
  OwnedPlan p = make_plan(h, w);
  const SliceTensor x = tensor_from(in);
  SliceTensor out(h, p.plan.spectrum_width(), 3);
  AlignedBuffer scratch = make_scratch(h, w, 3);
  p.plan.forward(x.view(), x.stride, out.view(), out.stride, 0, 3, scratch.span());
  const ErrorStats e = compare(out, want);
  EXPECT_LE(e.max_err, kRelTolerance * e.scale);
  std::printf("[ golden %s ] rfft2 max|err| / max|X| = %.3g\n", tag().c_str(), e.ratio());
}

TEST_P(Rfft2Golden, InverseMatchesTorchIrfft2OnANonHermitianSpectrum) {
  const auto [h, w] = GetParam();
  const NpyArray<float> in = load("irfft2_" + tag() + "_in.npy");
  const NpyArray<float> want = load("irfft2_" + tag() + "_out.npy");
  ASSERT_EQ(in.shape, (std::vector<std::size_t>{std::size_t(h), std::size_t(2 * (w / 2 + 1)), 3}));
  ASSERT_EQ(want.shape, (std::vector<std::size_t>{std::size_t(h), std::size_t(w), 3}));
  OwnedPlan p = make_plan(h, w);
  const SliceTensor y = tensor_from(in);
  SliceTensor out(h, w, 3);
  AlignedBuffer scratch = make_scratch(h, w, 3);
  p.plan.inverse(y.view(), y.stride, out.view(), out.stride, 0, 3, scratch.span());
  const ErrorStats e = compare(out, want);
  EXPECT_LE(e.max_err, kRelTolerance * e.scale);
  std::printf("[ golden %s ] irfft2 max|err| / max|x| = %.3g\n", tag().c_str(), e.ratio());
}

INSTANTIATE_TEST_SUITE_P(TorchSizes, Rfft2Golden,
                         ::testing::Values(Size{6, 10}, Size{8, 16}, Size{5, 12}, Size{1, 8}),
                         [](const auto& param_info) {
                           return std::to_string(param_info.param.h) + "x" +
                                  std::to_string(param_info.param.w);
                         });

}  // namespace
}  // namespace panonav::fft::testing
