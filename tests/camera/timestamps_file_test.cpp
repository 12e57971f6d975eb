// SPDX-License-Identifier: Apache-2.0
// The strict timestamps-file parser of folder replay: what it accepts, and that each kind of
// bad line is refused with the file name and line number.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "replay/timestamps_file.hpp"

namespace panonav::replay {
namespace {

TEST(TimestampsFile, AcceptsOneIncreasingIntegerPerLine) {
  auto r = parse_timestamps("0\n33333333\n66666667\n9223372036854775807\n", "ts.txt");
  ASSERT_TRUE(r.is_ok()) << r.status().to_string();
  EXPECT_EQ(*r, (std::vector<std::int64_t>{0, 33333333, 66666667, 9223372036854775807}));
  // The last line may lack its newline.
  r = parse_timestamps("5\n7", "ts.txt");
  ASSERT_TRUE(r.is_ok());
  EXPECT_EQ(*r, (std::vector<std::int64_t>{5, 7}));
}

TEST(TimestampsFile, RefusesBadLinesNamingFileAndLine) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"1\n2\n\n4\n", "ts.txt:3: empty line"},
      {"1\n12a\n", "ts.txt:2: '12a' is not a whole number of nanoseconds (digits only)"},
      {"-5\n", "ts.txt:1: '-5' is not a whole number"},
      {"+5\n", "ts.txt:1: '+5' is not a whole number"},
      {" 5\n", "ts.txt:1: ' 5' is not a whole number"},
      {"5 \n", "ts.txt:1: '5 ' is not a whole number"},
      {"1\n9223372036854775808\n", "ts.txt:2: '9223372036854775808' is out of range"},
      {"3\n7\n5\n", "ts.txt:3: 5 is not after 7 on line 2"},
      {"3\n3\n", "ts.txt:2: 3 is not after 3 on line 1"},
      {"1\r\n2\r\n", "ts.txt:1: carriage return"},
      {"", "ts.txt: no timestamps"},
      {"\n", "ts.txt:1: empty line"},
  };
  for (const auto& [text, message] : cases) {
    const auto r = parse_timestamps(text, "ts.txt");
    ASSERT_FALSE(r.is_ok()) << message;
    EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
    EXPECT_EQ(r.status().message().rfind(message, 0), 0u) << r.status().message();
  }
}

TEST(TimestampsFile, AMissingFileIsNotFound) {
  const auto r = read_timestamps_file("/nonexistent/timestamps.txt");
  EXPECT_EQ(r.status().code(), StatusCode::kNotFound);
  EXPECT_NE(r.status().message().find("/nonexistent/timestamps.txt"), std::string::npos);
}

}  // namespace
}  // namespace panonav::replay
