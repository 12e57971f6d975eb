// SPDX-License-Identifier: Apache-2.0
#include "cli_args.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace panonav::scenegen {
namespace {

using Args = std::vector<std::string>;

TEST(CliArgs, ParsesAllFlags) {
  auto a = parse_cli_args(
      Args{"--seed", "42", "--count", "3", "--width", "256", "--height", "128", "--out", "d"});
  ASSERT_TRUE(a.is_ok()) << a.status().to_string();
  EXPECT_EQ(a->seed, 42u);
  EXPECT_EQ(a->count, 3);
  EXPECT_EQ(a->width, 256);
  EXPECT_EQ(a->height, 128);
  EXPECT_EQ(a->out, "d");
  EXPECT_FALSE(a->bench);
}

TEST(CliArgs, DefaultsAndBench) {
  auto a = parse_cli_args(Args{"--bench"});
  ASSERT_TRUE(a.is_ok());
  EXPECT_TRUE(a->bench);
  EXPECT_EQ(a->width, 512);
  EXPECT_EQ(a->height, 256);
}

void expect_error(const Args& args, const std::string& needle) {
  auto a = parse_cli_args(args);
  ASSERT_FALSE(a.is_ok());
  EXPECT_EQ(a.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(a.status().message().find(needle), std::string::npos) << a.status().message();
}

TEST(CliArgs, BadArgumentsAreNamed) {
  expect_error({"--seed", "1"}, "--out DIR is required");
  expect_error({"--out", "d", "--count", "0"}, "--count must be in [1, 999999]");
  expect_error({"--out", "d", "--count", "x"}, "--count needs a whole number, got 'x'");
  expect_error({"--out", "d", "--seed", "-1"}, "--seed needs a whole number");
  expect_error({"--out", "d", "--width", "12a"}, "--width needs a whole number");
  expect_error({"--out", "d", "--width", "300", "--height", "100"}, "twice --height");
  expect_error({"--out"}, "--out needs a value");
  expect_error({"--out", "d", "--colour"}, "unknown argument '--colour'");
  expect_error({"--out", "d", "--seed", "18446744073709551615", "--count", "2"}, "overflows");
}

}  // namespace
}  // namespace panonav::scenegen
