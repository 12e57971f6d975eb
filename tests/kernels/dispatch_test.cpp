// SPDX-License-Identifier: Apache-2.0
#include "kernels/dispatch.hpp"

#include <gtest/gtest.h>
#include <stdlib.h>  // setenv, unsetenv (POSIX)

#include <string>

namespace panonav::kernels {
namespace {

class IsaEnvironment : public ::testing::Test {
 protected:
  void TearDown() override { unsetenv("PANONAV_ISA"); }
};

TEST_F(IsaEnvironment, UsableListIsBestFirstAndEndsWithScalar) {
  const auto isas = usable_isas();
  ASSERT_FALSE(isas.empty());
  EXPECT_EQ(isas.front(), best_isa());
  EXPECT_EQ(isas.back(), Isa::kScalar);
  for (Isa isa : isas) EXPECT_TRUE(isa_usable(isa));
#if defined(__aarch64__)
  EXPECT_EQ(best_isa(), Isa::kNeon);
#endif
#if !defined(__x86_64__)
  EXPECT_FALSE(isa_usable(Isa::kAvx2));
  EXPECT_FALSE(isa_usable(Isa::kAvx512));
#endif
#if !defined(__aarch64__)
  EXPECT_FALSE(isa_usable(Isa::kNeon));
#endif
}

TEST_F(IsaEnvironment, NamesRoundTrip) {
  for (Isa isa : {Isa::kScalar, Isa::kAvx2, Isa::kAvx512, Isa::kNeon}) {
    Result<Isa> parsed = parse_isa(isa_name(isa));
    ASSERT_TRUE(parsed.is_ok());
    EXPECT_EQ(*parsed, isa);
  }
  EXPECT_FALSE(parse_isa("sse9").is_ok());
  EXPECT_FALSE(parse_isa("").is_ok());
}

TEST_F(IsaEnvironment, UnsetMeansBest) {
  unsetenv("PANONAV_ISA");
  Result<Isa> isa = selected_isa();
  ASSERT_TRUE(isa.is_ok());
  EXPECT_EQ(*isa, best_isa());
}

TEST_F(IsaEnvironment, OverrideSelectsEveryUsableIsa) {
  for (Isa want : usable_isas()) {
    setenv("PANONAV_ISA", isa_name(want), 1);
    Result<Isa> isa = selected_isa();
    ASSERT_TRUE(isa.is_ok()) << isa.status().to_string();
    EXPECT_EQ(*isa, want);
  }
}

TEST_F(IsaEnvironment, OverrideRefusesUnknownAndUnusable) {
  setenv("PANONAV_ISA", "avx1024", 1);
  Result<Isa> bad = selected_isa();
  ASSERT_FALSE(bad.is_ok());
  EXPECT_EQ(bad.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(bad.status().message().find("avx1024"), std::string::npos);
  EXPECT_NE(bad.status().message().find("PANONAV_ISA"), std::string::npos);

  for (Isa isa : {Isa::kAvx2, Isa::kAvx512, Isa::kNeon}) {
    if (isa_usable(isa)) continue;
    setenv("PANONAV_ISA", isa_name(isa), 1);
    Result<Isa> refused = selected_isa();
    ASSERT_FALSE(refused.is_ok()) << isa_name(isa);
    EXPECT_EQ(refused.status().code(), StatusCode::kUnsupported);
    EXPECT_NE(refused.status().message().find(isa_name(isa)), std::string::npos);
  }
}

}  // namespace
}  // namespace panonav::kernels
