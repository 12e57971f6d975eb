// SPDX-License-Identifier: Apache-2.0
// The int8 peak loop of every usable ISA really performs the multiply-accumulates that
// measure_int8_peak_gmacs counts: lane 0 of an accumulator after n steps holds n * group * x * w.
#include "app/int8_peak.hpp"

#include <gtest/gtest.h>

#include <utility>

namespace panonav::app {
namespace {

TEST(Int8Peak, EachStepAddsGroupProductsPerLane) {
  for (kernels::Isa isa : kernels::usable_isas()) {
    const Int8PeakLoop& loop = int8_peak_loop(isa);
    SCOPED_TRACE(loop.instruction);
    ASSERT_GT(loop.accumulators, 0);
    ASSERT_GT(loop.lanes, 0);
    ASSERT_GT(loop.group, 0);
    for (long reps : {1L, 3L}) {
      for (auto [x, w] : {std::pair<int, int>{1, 1}, {3, -5}, {127, -128}}) {
        const std::int64_t expect =
            static_cast<std::int64_t>(reps) * kInt8PeakInner * loop.group * x * w;
        EXPECT_EQ(loop.run(reps, static_cast<std::int8_t>(x), static_cast<std::int8_t>(w)),
                  static_cast<std::uint32_t>(expect))
            << "reps " << reps << " x " << x << " w " << w;
      }
    }
  }
}

TEST(Int8Peak, FollowsTheInt8KernelsOfTheIsa) {
  const Int8PeakLoop& scalar = int8_peak_loop(kernels::Isa::kScalar);
  EXPECT_STREQ(scalar.instruction, "scalar multiply-add");
  if (kernels::isa_usable(kernels::Isa::kAvx512)) {
    const bool vnni = kernels::isa_extension_usable(kernels::IsaExtension::kAvx512Vnni);
    EXPECT_STREQ(int8_peak_loop(kernels::Isa::kAvx512).instruction,
                 vnni ? "vpdpbusd zmm" : "vpmaddwd+vpaddd ymm");
  }
  if (kernels::isa_usable(kernels::Isa::kNeon)) {
    const bool dot = kernels::isa_extension_usable(kernels::IsaExtension::kNeonDot);
    EXPECT_STREQ(int8_peak_loop(kernels::Isa::kNeon).instruction, dot ? "sdot" : "smlal");
  }
}

TEST(Int8Peak, MeasuresAPositiveRate) {
  const char* insn = nullptr;
  const double g = measure_int8_peak_gmacs(kernels::Isa::kScalar, 0.01, &insn);
  ASSERT_NE(insn, nullptr);
  EXPECT_STREQ(insn, "scalar multiply-add");
  EXPECT_GT(g, 0.0);
}

}  // namespace
}  // namespace panonav::app
