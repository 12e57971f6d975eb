// SPDX-License-Identifier: Apache-2.0
// The command-line parser against a table of its own: both spellings of a value, flags, help,
// repeats (an error unless declared repeatable), defaults and ranges from the table, and the
// operand and required-option checks.
#include "app/cli_args.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace panonav::app {
namespace {

constexpr OperandSpec kOperands[] = {{.name = "IN", .help = "input"},
                                     {.name = "EXTRA", .help = "more", .optional = true}};
constexpr OptionSpec kOptions[] = {
    {.name = "out", .value = "DIR", .help = "output", .required = true},
    {.name = "count", .value = "N", .help = "how many", .fallback = "3", .min = 1, .max = 9},
    {.name = "name", .value = "S", .help = "a name", .fallback = "anon"},
    {.name = "tag", .value = "T", .help = "tags", .repeatable = true},
    {.name = "fast", .value = "", .help = "a flag"},
};
constexpr CommandSpec kSpec{
    .name = "demo", .summary = "a test command", .operands = kOperands, .options = kOptions};

Result<Args> parse(std::vector<std::string> words) {
  std::vector<char*> argv = {const_cast<char*>("panonav"), const_cast<char*>("demo")};
  for (std::string& w : words) argv.push_back(w.data());
  return Args::parse(static_cast<int>(argv.size()), argv.data(), 2, kSpec);
}

void expect_error(std::vector<std::string> words, const std::string& message) {
  auto a = parse(std::move(words));
  ASSERT_FALSE(a.is_ok());
  EXPECT_NE(a.status().message().find(message), std::string::npos) << a.status().to_string();
}

TEST(CliArgs, BothSpellingsOfAValue) {
  auto a = parse({"in", "--out", "d", "--count=4", "--name=a=b", "--fast"});
  ASSERT_TRUE(a.is_ok()) << a.status().to_string();
  EXPECT_EQ(a->positional(), (std::vector<std::string>{"in"}));
  EXPECT_EQ(a->get("out"), "d");
  EXPECT_EQ(*a->get_int("count"), 4);
  EXPECT_EQ(a->get("name"), "a=b");  // only the first '=' splits
  EXPECT_TRUE(a->flag("fast"));
  EXPECT_TRUE(a->check_usage().is_ok());
}

TEST(CliArgs, DefaultsComeFromTheTable) {
  auto a = parse({"in", "--out", "d"});
  ASSERT_TRUE(a.is_ok());
  EXPECT_FALSE(a->has("count"));
  EXPECT_EQ(*a->get_int("count"), 3);
  EXPECT_EQ(*a->get_int_or("count", 7), 7);
  EXPECT_EQ(a->get("name"), "anon");
  EXPECT_EQ(a->get("tag"), "");
  EXPECT_FALSE(a->flag("fast"));
}

TEST(CliArgs, RangesAreTheTables) {
  auto a = parse({"in", "--out", "d", "--count", "10"});
  ASSERT_TRUE(a.is_ok());
  auto c = a->get_int("count");
  ASSERT_FALSE(c.is_ok());
  EXPECT_EQ(c.status().message(), "--count must be an integer in 1..9, got '10'");
  EXPECT_FALSE(a->get_int("name").is_ok());  // not an integer option
}

TEST(CliArgs, ARepeatIsAnErrorUnlessDeclaredRepeatable) {
  expect_error({"--count", "1", "--count=2"}, "option --count is given more than once");
  expect_error({"--fast", "--fast"}, "option --fast is given more than once");
  auto a = parse({"in", "--out", "d", "--tag", "x", "--tag=y"});
  ASSERT_TRUE(a.is_ok()) << a.status().to_string();
  EXPECT_EQ(a->get_all("tag"), (std::vector<std::string>{"x", "y"}));
  EXPECT_EQ(a->get("tag"), "y");
}

TEST(CliArgs, BadOptionsAreNamed) {
  expect_error({"--bogus"}, "unknown option --bogus");
  expect_error({"--bogus=1"}, "unknown option --bogus");
  expect_error({"--out"}, "option --out needs a value");
  expect_error({"--out="}, "option --out needs a value");
  expect_error({"--fast=1"}, "option --fast takes no value");
}

TEST(CliArgs, HelpStopsParsingAndSkipsTheUsageChecks) {
  for (const char* h : {"-h", "--help"}) {
    auto a = parse({"--count=1", h, "--bogus"});
    ASSERT_TRUE(a.is_ok()) << h;
    EXPECT_TRUE(a->help());
  }
  // As a value it is a value.
  auto a = parse({"in", "--out", "-h"});
  ASSERT_TRUE(a.is_ok());
  EXPECT_FALSE(a->help());
  EXPECT_EQ(a->get("out"), "-h");
}

TEST(CliArgs, UsageChecksNameWhatIsMissing) {
  auto a = parse({"--out", "d"});
  ASSERT_TRUE(a.is_ok());
  EXPECT_EQ(a->check_usage().message(), "missing operand IN");
  a = parse({"in"});
  ASSERT_TRUE(a.is_ok());
  EXPECT_EQ(a->check_usage().message(), "missing option --out");
  a = parse({"in", "extra", "--out", "d"});
  ASSERT_TRUE(a.is_ok());
  EXPECT_TRUE(a->check_usage().is_ok());
  a = parse({"in", "extra", "third", "--out", "d"});
  ASSERT_TRUE(a.is_ok());
  EXPECT_EQ(a->check_usage().message(), "unexpected operand 'third'");
}

}  // namespace
}  // namespace panonav::app
