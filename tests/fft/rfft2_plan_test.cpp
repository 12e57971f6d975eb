// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "common/alloc_counter.hpp"
#include "rfft2_harness.hpp"

namespace panonav::fft::testing {
namespace {

Status init_status(int h, int w) {
  AlignedBuffer storage(1 << 16);
  Rfft2Plan plan;
  return plan.init(h, w, storage.span());
}

TEST(Rfft2Plan, RejectsOddWidthNamingIt) {
  for (int w : {1, 3, 7, 255}) {
    const Status s = init_status(4, w);
    EXPECT_EQ(s.code(), StatusCode::kInvalidArgument) << w;
    EXPECT_NE(s.message().find("W must be even, got W=" + std::to_string(w)), std::string::npos)
        << s.message();
    EXPECT_EQ(Rfft2Plan::persistent_bytes(4, w), 0u);
    EXPECT_EQ(Rfft2Plan::scratch_bytes(4, w, 3), 0u);
  }
}

TEST(Rfft2Plan, RejectsNonPositiveSizes) {
  for (auto [h, w] : {std::pair{0, 8}, std::pair{-2, 8}, std::pair{4, 0}, std::pair{4, -6}}) {
    const Status s = init_status(h, w);
    EXPECT_EQ(s.code(), StatusCode::kInvalidArgument) << h << "x" << w;
    EXPECT_NE(s.message().find("sizes must be positive"), std::string::npos) << s.message();
    EXPECT_EQ(Rfft2Plan::persistent_bytes(h, w), 0u);
  }
  EXPECT_EQ(Rfft2Plan::scratch_bytes(4, 8, 0), 0u);
}

TEST(Rfft2Plan, RejectsSizesBeyondTheSupportedRange) {
  const Status s = init_status((1 << 20) + 1, 8);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("not supported"), std::string::npos) << s.message();
}

TEST(Rfft2Plan, RejectsTooSmallOrMisalignedStorage) {
  const std::size_t need = Rfft2Plan::persistent_bytes(16, 32);
  ASSERT_GT(need, 0u);
  AlignedBuffer storage(need + 64);
  Rfft2Plan plan;
  const Status small = plan.init(16, 32, storage.span().first(need - 1));
  EXPECT_EQ(small.code(), StatusCode::kResourceExhausted);
  EXPECT_NE(small.message().find("needs " + std::to_string(need)), std::string::npos)
      << small.message();
  const Status misaligned = plan.init(16, 32, storage.span().subspan(4, need));
  EXPECT_EQ(misaligned.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(misaligned.message().find("64-byte aligned"), std::string::npos);
  EXPECT_TRUE(plan.init(16, 32, storage.span().first(need)).is_ok());
  EXPECT_EQ(plan.height(), 16);
  EXPECT_EQ(plan.width(), 32);
  EXPECT_EQ(plan.spectrum_width(), 34);
}

// Storage and scratch of exactly the reported sizes, followed by guard bytes that must survive.
TEST(Rfft2Plan, StaysInsideExactlySizedStorageAndScratch) {
  constexpr std::size_t kGuard = 256;
  for (Size s : {Size{13, 26}, Size{64, 128}, Size{1, 2}, Size{49, 34}}) {
    for (int channels : {1, 5, 64, 70}) {
      SCOPED_TRACE(testing_size_label(s.h, s.w, channels));
      const std::size_t pbytes = Rfft2Plan::persistent_bytes(s.h, s.w);
      const std::size_t sbytes = Rfft2Plan::scratch_bytes(s.h, s.w, channels);
      AlignedBuffer storage(pbytes + kGuard);
      AlignedBuffer scratch(sbytes + kGuard);
      std::memset(storage.data(), 0xA5, storage.size());
      std::memset(scratch.data(), 0xA5, scratch.size());
      Rfft2Plan plan;
      ASSERT_TRUE(plan.init(s.h, s.w, storage.span().first(pbytes)).is_ok());
      SliceTensor in(s.h, s.w, channels);
      fill_random(in, 2);
      SliceTensor spec(s.h, plan.spectrum_width(), channels);
      SliceTensor back(s.h, s.w, channels);
      // Every smaller channel range fits the same scratch.
      for (int ce : {1, channels / 2 + 1, channels}) {
        plan.forward(in.view(), in.stride, spec.view(), spec.stride, 0, ce,
                     scratch.span().first(sbytes));
        plan.inverse(spec.view(), spec.stride, back.view(), back.stride, 0, ce,
                     scratch.span().first(sbytes));
      }
      int damaged = 0;
      for (std::size_t i = 0; i < kGuard; ++i) {
        damaged += storage.data()[pbytes + i] != std::byte{0xA5};
        damaged += scratch.data()[sbytes + i] != std::byte{0xA5};
      }
      EXPECT_EQ(damaged, 0);
      ErrorStats e;
      for (int c = 0; c < channels; ++c) e.merge(compare_real(back, c, channel_of(in, c)));
      EXPECT_LE(e.max_err, kRelTolerance * e.scale);
    }
  }
}

TEST(Rfft2Plan, InitForwardAndInverseDoNotAllocate) {
  const int h = 32, w = 64, channels = 17;
  AlignedBuffer storage(Rfft2Plan::persistent_bytes(h, w));
  AlignedBuffer scratch = make_scratch(h, w, channels);
  SliceTensor in(h, w, channels);
  fill_random(in, 4);
  SliceTensor spec(h, 2 * (w / 2 + 1), channels);
  SliceTensor back(h, w, channels);
  Rfft2Plan plan;
  std::size_t allocations = 0;
  bool ok = false;
  {
    const std::uint64_t before = panonav::testing::allocation_count();
    ok = plan.init(h, w, storage.span()).is_ok();
    plan.forward(in.view(), in.stride, spec.view(), spec.stride, 0, channels, scratch.span());
    plan.inverse(spec.view(), spec.stride, back.view(), back.stride, 0, channels, scratch.span());
    allocations = panonav::testing::allocation_count() - before;
  }
  ASSERT_TRUE(ok);
  EXPECT_EQ(allocations, 0u);
  // The counter itself works. A direct call, because compilers may elide new-expressions.
  {
    const std::uint64_t before = panonav::testing::allocation_count();
    void* p = ::operator new(16);
    EXPECT_GE(panonav::testing::allocation_count() - before, 1u);
    ::operator delete(p);
  }
}

TEST(Rfft2Plan, ContractViolationsAbortInsteadOfCorruptingMemory) {
  const int h = 8, w = 16;
  OwnedPlan p = make_plan(h, w);
  SliceTensor in(h, w, 4);
  fill_random(in, 1);
  SliceTensor out(h, p.plan.spectrum_width(), 4);
  const std::size_t need = Rfft2Plan::scratch_bytes(h, w, 4);
  AlignedBuffer scratch(need);
  EXPECT_DEATH(p.plan.forward(in.view(), in.stride, out.view(), out.stride, 0, 4,
                              scratch.span().first(need / 2)),
               "scratch of");
  Rfft2Plan uninitialised;
  EXPECT_DEATH(
      uninitialised.forward(in.view(), in.stride, out.view(), out.stride, 0, 4, scratch.span()),
      "without a successful init");
}

}  // namespace
}  // namespace panonav::fft::testing
