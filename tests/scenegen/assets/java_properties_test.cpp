// SPDX-License-Identifier: Apache-2.0
// The .properties syntax, case by case, against what java.util.Properties.load gives.
#include "assets/java_properties.hpp"

#include <gtest/gtest.h>

#include <string>

namespace panonav::scenegen {
namespace {

JavaProperties parse(const std::string& text) {
  const auto* b = reinterpret_cast<const std::uint8_t*>(text.data());
  Result<JavaProperties> r = parse_java_properties({b, text.size()}, "test.properties");
  EXPECT_TRUE(r.is_ok()) << r.status().to_string();
  return r.is_ok() ? r.value() : JavaProperties{};
}

std::string value(const JavaProperties& p, const std::string& key) {
  const std::string* v = p.find(key);
  return v != nullptr ? *v : "<absent>";
}

TEST(JavaProperties, SeparatorsAndBlanks) {
  const JavaProperties p = parse(
      "a=1\n"
      "b = 2\n"
      "c:3\n"
      "d : 4\n"
      "e 5\n"
      "  f\t=\t six words here  \n"
      "g\n"
      "h=\n"
      "dropOnTopElevation#-1\n");
  EXPECT_EQ(value(p, "a"), "1");
  EXPECT_EQ(value(p, "b"), "2");
  EXPECT_EQ(value(p, "c"), "3");
  EXPECT_EQ(value(p, "d"), "4");
  EXPECT_EQ(value(p, "e"), "5");
  EXPECT_EQ(value(p, "f"), "six words here  ");  // trailing blanks belong to the value
  EXPECT_EQ(value(p, "g"), "");
  EXPECT_EQ(value(p, "h"), "");
  EXPECT_EQ(value(p, "dropOnTopElevation#-1"), "");
  EXPECT_EQ(p.values.size(), 9u);
}

TEST(JavaProperties, CommentsAndLineEnds) {
  const JavaProperties p = parse("# comment\r\n! also\rx=1\r\n   # indented comment\n\n y=2");
  EXPECT_EQ(p.values.size(), 2u);
  EXPECT_EQ(value(p, "x"), "1");
  EXPECT_EQ(value(p, "y"), "2");
}

TEST(JavaProperties, Escapes) {
  const JavaProperties p = parse(
      "name#269=Bill 10\\u20ac\n"
      "key\\:with\\=seps\\ and\\ blank = v\n"
      "tabs=a\\tb\\nc\\rd\\fe\n"
      "other=\\q\\\\\\#\n"
      "emoji=\\uD83D\\uDE00\n");
  EXPECT_EQ(value(p, "name#269"), "Bill 10\xE2\x82\xAC");  // U+20AC in UTF-8
  EXPECT_EQ(value(p, "key:with=seps and blank"), "v");
  EXPECT_EQ(value(p, "tabs"), "a\tb\nc\rd\fe");
  EXPECT_EQ(value(p, "other"), "q\\#");
  EXPECT_EQ(value(p, "emoji"), "\xF0\x9F\x98\x80");  // U+1F600 from its surrogate pair
}

TEST(JavaProperties, Continuations) {
  const JavaProperties p = parse(
      "list=one, \\\n"
      "      two, \\\r\n"
      "\tthree\n"
      "even=ends with two backslashes\\\\\n"
      "next=x\n"
      "# a comment ending in a backslash \\\n"
      "after=y\n"
      "last=dangling\\");
  EXPECT_EQ(value(p, "list"), "one, two, three");
  EXPECT_EQ(value(p, "even"), "ends with two backslashes\\");
  EXPECT_EQ(value(p, "next"), "x");
  EXPECT_EQ(value(p, "after"), "y");
  EXPECT_EQ(value(p, "last"), "dangling");
}

TEST(JavaProperties, Latin1BytesBecomeUtf8AndLastKeyWins) {
  const JavaProperties p = parse("name=Frame H\xF4i An\nlicense=\xA9 eTeks\nname=Parking 90\xB0\n");
  EXPECT_EQ(value(p, "name"), "Parking 90\xC2\xB0");
  EXPECT_EQ(value(p, "license"), "\xC2\xA9 eTeks");
}

TEST(JavaProperties, MalformedEscapesNameTheLine) {
  for (const std::string bad : {"a=1\nb=\\u12\n", "a=1\nb=\\u12G4\n", "a=1\nb=\\uD83Dx\n",
                                "a=1\nb=\\uDE00\n", "a=1\nb=x\\uD83D\n"}) {
    const auto* bytes = reinterpret_cast<const std::uint8_t*>(bad.data());
    const Result<JavaProperties> r = parse_java_properties({bytes, bad.size()}, "cat.properties");
    ASSERT_FALSE(r.is_ok()) << bad;
    EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
    EXPECT_NE(r.status().message().find("cat.properties:2"), std::string::npos)
        << r.status().message();
  }
}

TEST(JavaProperties, EscapeCannotReachIntoTheNextEntry) {
  // The value ends at the line's end: "\u00" followed by a new line is malformed, not "\u00" +
  // the next line's first two characters.
  const std::string text = "a=\\u00\n41=b\n";
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(text.data());
  EXPECT_FALSE(parse_java_properties({bytes, text.size()}, "t").is_ok());
}

}  // namespace
}  // namespace panonav::scenegen
