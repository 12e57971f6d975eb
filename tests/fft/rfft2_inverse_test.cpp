// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <vector>

#include "rfft2_harness.hpp"

namespace panonav::fft::testing {
namespace {

TEST(Rfft2Inverse, MatchesIrfft2DefinitionOnNonHermitianSpectra) {
  // Random spectra: every bin, including the imaginary parts of the DC and Nyquist columns,
  // is an independent value, as after the network's spectral 1x1 conv and PReLU.
  double worst = 0;
  for (Size s : kTestSizes) {
    for (int channels : test_channel_counts(s)) {
      SCOPED_TRACE(testing_size_label(s.h, s.w, channels));
      OwnedPlan p = make_plan(s.h, s.w);
      SliceTensor spec(s.h, p.plan.spectrum_width(), channels);
      fill_random(spec, 31u * s.h + s.w + channels);
      SliceTensor out(s.h, s.w, channels);
      AlignedBuffer scratch = make_scratch(s.h, s.w, channels);
      p.plan.inverse(spec.view(), spec.stride, out.view(), out.stride, 0, channels, scratch.span());
      ErrorStats e;
      for (int c = 0; c < channels; ++c) {
        e.merge(compare_real(out, c, reference_irfft2(spectrum_of(spec, c), s.h, s.w)));
      }
      EXPECT_LE(e.max_err, kRelTolerance * e.scale);
      worst = std::max(worst, e.ratio());
    }
  }
  std::printf("[ rfft2 inverse ] worst max|err| / max|x| = %.3g\n", worst);
}

TEST(Rfft2Inverse, SingleRowIgnoresImaginaryDcAndNyquist) {
  // With H = 1 there is no transform over H, so Im Y[0] and Im Y[W/2] reach nothing.
  const int h = 1, w = 12, channels = 4;
  OwnedPlan p = make_plan(h, w);
  const int wf = w / 2 + 1;
  SliceTensor spec(h, p.plan.spectrum_width(), channels);
  fill_random(spec, 3);
  SliceTensor a(h, w, channels), b(h, w, channels);
  AlignedBuffer scratch = make_scratch(h, w, channels);
  p.plan.inverse(spec.view(), spec.stride, a.view(), a.stride, 0, channels, scratch.span());
  for (int c = 0; c < channels; ++c) {
    spec.at(0, wf, c) = 100.0f + c;
    spec.at(0, wf + w / 2, c) = -50.0f;
  }
  p.plan.inverse(spec.view(), spec.stride, b.view(), b.stride, 0, channels, scratch.span());
  EXPECT_EQ(a.data, b.data);
}

TEST(Rfft2Inverse, ChannelSliceOfWiderTensorsLeavesTheRestUntouched) {
  const Size s{5, 12};
  OwnedPlan p = make_plan(s.h, s.w);
  SliceTensor spec(s.h, p.plan.spectrum_width(), 6, 9, 3);
  fill_random(spec, 8);
  const std::vector<float> spec_before = spec.data;
  SliceTensor out(s.h, s.w, 6, 13, 1);
  AlignedBuffer scratch = make_scratch(s.h, s.w, 4);
  p.plan.inverse(spec.view(), spec.stride, out.view(), out.stride, 2, 6, scratch.span());
  EXPECT_EQ(spec.data, spec_before);
  EXPECT_EQ(touched_outside(out, 2, 6), 0);
  for (int c = 2; c < 6; ++c) {
    const ErrorStats e = compare_real(out, c, reference_irfft2(spectrum_of(spec, c), s.h, s.w));
    EXPECT_LE(e.max_err, kRelTolerance * e.scale) << "channel " << c;
  }
}

TEST(Rfft2Inverse, MoreChannelsThanOneLaneBlockAndSplitRangesAgreeBitwise) {
  const Size s{12, 24};
  const int channels = 70;
  OwnedPlan p = make_plan(s.h, s.w);
  SliceTensor spec(s.h, p.plan.spectrum_width(), channels);
  fill_random(spec, 21);
  SliceTensor whole(s.h, s.w, channels), split(s.h, s.w, channels);
  AlignedBuffer scratch = make_scratch(s.h, s.w, channels);
  p.plan.inverse(spec.view(), spec.stride, whole.view(), whole.stride, 0, channels, scratch.span());
  for (auto [b, e] : {std::pair{0, 3}, std::pair{3, 40}, std::pair{40, 70}}) {
    AlignedBuffer part = make_scratch(s.h, s.w, e - b);
    p.plan.inverse(spec.view(), spec.stride, split.view(), split.stride, b, e, part.span());
  }
  EXPECT_EQ(std::memcmp(whole.data.data(), split.data.data(), whole.data.size() * sizeof(float)),
            0);
  ErrorStats err;
  for (int c = 0; c < channels; ++c) {
    err.merge(compare_real(whole, c, reference_irfft2(spectrum_of(spec, c), s.h, s.w)));
  }
  EXPECT_LE(err.max_err, kRelTolerance * err.scale);
}

TEST(Rfft2RoundTrip, InverseOfForwardRestoresTheInput) {
  double worst = 0;
  for (Size s : kTestSizes) {
    const int channels = s.h * s.w <= 64 * 128 ? 17 : 3;
    SCOPED_TRACE(testing_size_label(s.h, s.w, channels));
    OwnedPlan p = make_plan(s.h, s.w);
    SliceTensor in(s.h, s.w, channels);
    fill_random(in, 7u * s.h + s.w);
    SliceTensor spec(s.h, p.plan.spectrum_width(), channels);
    SliceTensor back(s.h, s.w, channels);
    AlignedBuffer scratch = make_scratch(s.h, s.w, channels);
    p.plan.forward(in.view(), in.stride, spec.view(), spec.stride, 0, channels, scratch.span());
    p.plan.inverse(spec.view(), spec.stride, back.view(), back.stride, 0, channels, scratch.span());
    ErrorStats e;
    for (int c = 0; c < channels; ++c) e.merge(compare_real(back, c, channel_of(in, c)));
    EXPECT_LE(e.max_err, kRelTolerance * e.scale);
    worst = std::max(worst, e.ratio());
  }
  std::printf("[ rfft2 round trip ] worst max|err| / max|x| = %.3g\n", worst);
}

}  // namespace
}  // namespace panonav::fft::testing
