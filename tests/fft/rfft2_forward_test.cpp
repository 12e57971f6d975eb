// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <cstdio>
#include <numbers>
#include <thread>
#include <utility>
#include <vector>

#include "rfft2_harness.hpp"

namespace panonav::fft::testing {
namespace {

ErrorStats forward_vs_reference(Size s, int channels, std::uint32_t seed) {
  OwnedPlan p = make_plan(s.h, s.w);
  SliceTensor in(s.h, s.w, channels);
  fill_random(in, seed);
  SliceTensor out(s.h, p.plan.spectrum_width(), channels);
  AlignedBuffer scratch = make_scratch(s.h, s.w, channels);
  p.plan.forward(in.view(), in.stride, out.view(), out.stride, 0, channels, scratch.span());
  ErrorStats total;
  for (int c = 0; c < channels; ++c) {
    total.merge(compare_spectrum(out, c, reference_rfft2(channel_of(in, c), s.h, s.w)));
  }
  return total;
}

TEST(Rfft2Forward, MatchesDoubleDftAcrossSizesAndChannels) {
  double worst = 0;
  for (Size s : kTestSizes) {
    for (int channels : test_channel_counts(s)) {
      SCOPED_TRACE(testing_size_label(s.h, s.w, channels));
      const ErrorStats e = forward_vs_reference(s, channels, 17u * s.h + s.w + channels);
      EXPECT_LE(e.max_err, kRelTolerance * e.scale);
      worst = std::max(worst, e.ratio());
    }
  }
  std::printf("[ rfft2 forward ] worst max|err| / max|X| = %.3g\n", worst);
}

TEST(Rfft2Forward, MoreChannelsThanOneLaneBlock) {
  // 70 channels are processed as a 64-channel block and a 6-channel block.
  const ErrorStats e = forward_vs_reference({6, 12}, 70, 99);
  EXPECT_LE(e.max_err, kRelTolerance * e.scale);
}

TEST(Rfft2Forward, ChannelSliceOfWiderTensorsLeavesTheRestUntouched) {
  const Size s{6, 20};
  OwnedPlan p = make_plan(s.h, s.w);
  // The input view is channels [2, 7) of a 12-channel tensor; the output view is channels
  // [4, 9) of an 11-channel tensor. Only the view's channels [1, 4) are transformed.
  SliceTensor in(s.h, s.w, 5, 12, 2);
  fill_random(in, 5);
  const std::vector<float> in_before = in.data;
  SliceTensor out(s.h, p.plan.spectrum_width(), 5, 11, 4);
  AlignedBuffer scratch = make_scratch(s.h, s.w, 3);
  p.plan.forward(in.view(), in.stride, out.view(), out.stride, 1, 4, scratch.span());

  EXPECT_EQ(in.data, in_before);
  EXPECT_EQ(touched_outside(out, 1, 4), 0);
  for (int c = 1; c < 4; ++c) {
    const ErrorStats e = compare_spectrum(out, c, reference_rfft2(channel_of(in, c), s.h, s.w));
    EXPECT_LE(e.max_err, kRelTolerance * e.scale) << "channel " << c;
  }
}

TEST(Rfft2Forward, SplitChannelRangesOnThreadsGiveTheSameBits) {
  // Callers split channels across threads; how they split must not change a single bit.
  const Size s{24, 48};
  const int channels = 17;
  OwnedPlan p = make_plan(s.h, s.w);
  SliceTensor in(s.h, s.w, channels);
  fill_random(in, 11);
  SliceTensor whole(s.h, p.plan.spectrum_width(), channels);
  AlignedBuffer scratch = make_scratch(s.h, s.w, channels);
  p.plan.forward(in.view(), in.stride, whole.view(), whole.stride, 0, channels, scratch.span());

  SliceTensor split(s.h, p.plan.spectrum_width(), channels);
  const std::vector<std::pair<int, int>> ranges = {{0, 1}, {1, 6}, {6, 17}};
  std::vector<AlignedBuffer> scratches;
  for (auto [b, e] : ranges) scratches.push_back(make_scratch(s.h, s.w, e - b));
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < ranges.size(); ++i) {
    threads.emplace_back([&, i] {
      p.plan.forward(in.view(), in.stride, split.view(), split.stride, ranges[i].first,
                     ranges[i].second, scratches[i].span());
    });
  }
  for (auto& t : threads) t.join();
  ASSERT_EQ(whole.data.size(), split.data.size());
  EXPECT_EQ(std::memcmp(whole.data.data(), split.data.data(), whole.data.size() * sizeof(float)),
            0);
}

TEST(Rfft2Forward, KnownTransformOfAnImpulseAndAConstant) {
  // An impulse at (1, 2) has X[k1, k2] = exp(-2 pi i (k1 / H + 2 k2 / W)); a constant c has
  // H W c at DC and zero elsewhere.
  const int h = 4, w = 8;
  OwnedPlan p = make_plan(h, w);
  SliceTensor in(h, w, 2);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) in.at(y, x, 0) = 0.0f, in.at(y, x, 1) = 0.25f;
  in.at(1, 2, 0) = 1.0f;
  SliceTensor out(h, p.plan.spectrum_width(), 2);
  AlignedBuffer scratch = make_scratch(h, w, 2);
  p.plan.forward(in.view(), in.stride, out.view(), out.stride, 0, 2, scratch.span());
  const int wf = w / 2 + 1;
  for (int k1 = 0; k1 < h; ++k1) {
    for (int k2 = 0; k2 < wf; ++k2) {
      const double a = -2.0 * std::numbers::pi * (k1 * 1.0 / h + k2 * 2.0 / w);
      EXPECT_NEAR(out.at(k1, k2, 0), std::cos(a), 1e-6) << k1 << "," << k2;
      EXPECT_NEAR(out.at(k1, wf + k2, 0), std::sin(a), 1e-6) << k1 << "," << k2;
      EXPECT_EQ(out.at(k1, k2, 1), (k1 == 0 && k2 == 0) ? 8.0f : 0.0f) << k1 << "," << k2;
      EXPECT_EQ(out.at(k1, wf + k2, 1), 0.0f) << k1 << "," << k2;
    }
  }
}

}  // namespace
}  // namespace panonav::fft::testing
