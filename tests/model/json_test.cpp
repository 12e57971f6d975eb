// SPDX-License-Identifier: Apache-2.0
#include "model/json.hpp"

#include <gtest/gtest.h>

#include <string>

namespace panonav::json {
namespace {

Value parse_ok(std::string_view text) {
  Result<Value> r = parse(text);
  EXPECT_TRUE(r.is_ok()) << "input: " << text << "\n" << r.status().to_string();
  return r.is_ok() ? std::move(r).value() : Value();
}

// Parses `text`, expects failure, returns the message.
std::string parse_error(std::string_view text, ParseOptions options = {}) {
  Result<Value> r = parse(text, options);
  EXPECT_FALSE(r.is_ok()) << "accepted: " << text;
  if (r.is_ok()) return "";
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  return r.status().message();
}

std::string decode(std::string_view literal) {
  Value v = parse_ok(literal);
  EXPECT_TRUE(v.is_string()) << literal;
  return v.text();
}

TEST(Json, Literals) {
  EXPECT_TRUE(parse_ok("null").is_null());
  EXPECT_TRUE(parse_ok("true").as_bool());
  const Value f = parse_ok(" \t\r\nfalse\n ");
  EXPECT_TRUE(f.is_bool());
  EXPECT_FALSE(f.as_bool());
  EXPECT_NE(parse_error("nul").find("at byte 0"), std::string::npos);
  EXPECT_NE(parse_error("True").find("at byte 0"), std::string::npos);
  EXPECT_NE(parse_error("").find("end of input"), std::string::npos);
  EXPECT_NE(parse_error("   ").find("at byte 3"), std::string::npos);
}

TEST(Json, SimpleEscapes) {
  EXPECT_EQ(decode(R"("a\"b\\c\/d\be\ff\ng\rh\ti")"), "a\"b\\c/d\be\ff\ng\rh\ti");
  EXPECT_EQ(decode(R"("")"), "");
  EXPECT_NE(parse_error(R"("\x")").find("at byte 2"), std::string::npos);
  EXPECT_NE(parse_error(R"("\)").find("at byte 2"), std::string::npos);
  EXPECT_NE(parse_error(R"("abc)").find("close the string"), std::string::npos);
}

TEST(Json, UnicodeEscapesBecomeUtf8) {
  EXPECT_EQ(decode(R"("\u0041")"), "A");
  EXPECT_EQ(decode(R"("\u00e9\u00E9")"), "\xC3\xA9\xC3\xA9");
  EXPECT_EQ(decode(R"("\u20AC")"), "\xE2\x82\xAC");
  EXPECT_EQ(decode(R"("\uFFFF")"), "\xEF\xBF\xBF");
  EXPECT_EQ(decode(R"("x\u0000y")"), std::string("x\0y", 3));
  // U+1F600 as a surrogate pair, and the highest code point U+10FFFF.
  EXPECT_EQ(decode(R"("\uD83D\uDE00")"), "\xF0\x9F\x98\x80");
  EXPECT_EQ(decode(R"("\uDBFF\uDFFF")"), "\xF4\x8F\xBF\xBF");
}

TEST(Json, BadUnicodeEscapes) {
  EXPECT_NE(parse_error(R"("\u12")").find("4 hex digits"), std::string::npos);
  EXPECT_NE(parse_error(R"("\u12G4")").find("4 hex digits"), std::string::npos);
  const std::string lone_low = parse_error(R"("ab\uDC00")");
  EXPECT_NE(lone_low.find("at byte 3"), std::string::npos) << lone_low;
  EXPECT_NE(lone_low.find("lone low surrogate"), std::string::npos) << lone_low;
  EXPECT_NE(parse_error(R"("\uD800")").find("low surrogate"), std::string::npos);
  EXPECT_NE(parse_error(R"("\uD800x")").find("low surrogate"), std::string::npos);
  const std::string not_low = parse_error(R"("\uD800\u0041")");
  EXPECT_NE(not_low.find("at byte 7"), std::string::npos) << not_low;
  EXPECT_NE(parse_error(R"("\uD800\uD800")").find("low surrogate"), std::string::npos);
}

TEST(Json, RawUtf8IsValidated) {
  EXPECT_EQ(decode("\"caf\xC3\xA9 \xE2\x82\xAC \xF0\x9F\x98\x80\""),
            "caf\xC3\xA9 \xE2\x82\xAC \xF0\x9F\x98\x80");
  const char* bad[] = {
      "\"\x80\"",              // lone continuation byte
      "\"\xC0\xAF\"",          // overlong '/'
      "\"\xC1\xBF\"",          // overlong
      "\"\xE0\x80\xAF\"",      // overlong 3-byte
      "\"\xF0\x80\x80\xAF\"",  // overlong 4-byte
      "\"\xED\xA0\x80\"",      // UTF-16 surrogate encoded in UTF-8
      "\"\xF4\x90\x80\x80\"",  // above U+10FFFF
      "\"\xF5\x80\x80\x80\"",  // invalid lead byte
      "\"\xFF\"",
      "\"\xE2\x82\"",  // sequence cut by the closing quote
      "\"\xC3",        // sequence cut by the end of input
  };
  for (const char* s : bad) {
    const std::string msg = parse_error(s);
    EXPECT_NE(msg.find("at byte 1"), std::string::npos) << msg;
    EXPECT_NE(msg.find("UTF-8"), std::string::npos) << msg;
  }
  // Non-ASCII outside a string is not JSON.
  EXPECT_NE(parse_error("\xC3\xA9").find("byte 0xC3"), std::string::npos);
}

TEST(Json, ControlCharactersMustBeEscaped) {
  EXPECT_NE(parse_error("\"a\nb\"").find("at byte 2"), std::string::npos);
  EXPECT_NE(parse_error(std::string("\"a\0b\"", 5)).find("byte 0x00"), std::string::npos);
  EXPECT_NE(parse_error("\"\x1F\"").find("control character"), std::string::npos);
}

TEST(Json, IntegersAreExact) {
  EXPECT_EQ(parse_ok("0").as_int64(), 0);
  EXPECT_EQ(parse_ok("-0").as_int64(), 0);
  EXPECT_EQ(parse_ok("123").as_int64(), 123);
  EXPECT_EQ(parse_ok("9223372036854775807").as_int64(), INT64_MAX);
  EXPECT_EQ(parse_ok("-9223372036854775808").as_int64(), INT64_MIN);
  // 2^53 + 1 has no double; the integer must survive anyway (offsets past 8 PiB are absurd,
  // but the value must never be silently rounded).
  EXPECT_EQ(parse_ok("9007199254740993").as_int64(), 9007199254740993LL);
  const Value big = parse_ok("9223372036854775808");
  EXPECT_TRUE(big.is_number());
  EXPECT_FALSE(big.as_int64().has_value());
  EXPECT_DOUBLE_EQ(big.as_double(), 9223372036854775808.0);
  EXPECT_EQ(big.text(), "9223372036854775808");
}

TEST(Json, NonIntegersAreNotIntegers) {
  for (const char* s : {"1.5", "1.0", "1e3", "1E3", "-2.5e-3", "0.0"}) {
    const Value v = parse_ok(s);
    EXPECT_TRUE(v.is_number()) << s;
    EXPECT_FALSE(v.as_int64().has_value()) << s;
    EXPECT_EQ(v.text(), s);
  }
  EXPECT_DOUBLE_EQ(parse_ok("1.5").as_double(), 1.5);
  EXPECT_DOUBLE_EQ(parse_ok("-2.5e-3").as_double(), -0.0025);
  EXPECT_DOUBLE_EQ(parse_ok("1E+2").as_double(), 100.0);
  EXPECT_FLOAT_EQ(static_cast<float>(parse_ok("0.485").as_double()), 0.485f);
  EXPECT_FALSE(parse_ok("true").as_int64().has_value());
}

TEST(Json, MalformedNumbers) {
  EXPECT_NE(parse_error("01").find("at byte 1"), std::string::npos);
  EXPECT_NE(parse_error("-01").find("at byte 2"), std::string::npos);
  EXPECT_NE(parse_error("1.").find("after '.'"), std::string::npos);
  EXPECT_NE(parse_error("1.e5").find("after '.'"), std::string::npos);
  EXPECT_NE(parse_error("1e").find("exponent"), std::string::npos);
  EXPECT_NE(parse_error("1e+").find("exponent"), std::string::npos);
  EXPECT_NE(parse_error("-").find("digit"), std::string::npos);
  EXPECT_NE(parse_error("-a").find("digit"), std::string::npos);
  for (const char* s : {".5", "+1", "0x10", "Infinity", "-Infinity", "NaN"}) parse_error(s);
  EXPECT_NE(parse_error("1e400").find("range"), std::string::npos);
  EXPECT_NE(parse_error("[0, -1e999]").find("at byte 4"), std::string::npos);
}

TEST(Json, ArraysAndObjects) {
  const Value v = parse_ok(R"( {"b": [1, "x", null, [], {}], "a": {"c": true}} )");
  ASSERT_TRUE(v.is_object());
  ASSERT_EQ(v.members().size(), 2u);
  // Document order is kept.
  EXPECT_EQ(v.members()[0].key, "b");
  EXPECT_EQ(v.members()[1].key, "a");
  EXPECT_EQ(v.members()[0].key_offset, 2u);
  const Value* b = v.find("b");
  ASSERT_NE(b, nullptr);
  ASSERT_EQ(b->items().size(), 5u);
  EXPECT_EQ(b->items()[0].as_int64(), 1);
  EXPECT_EQ(b->items()[1].text(), "x");
  EXPECT_TRUE(b->items()[2].is_null());
  EXPECT_TRUE(b->items()[3].is_array());
  EXPECT_TRUE(b->items()[4].is_object());
  EXPECT_EQ(b->items()[1].offset(), 11u);
  ASSERT_NE(v.find("a"), nullptr);
  EXPECT_TRUE(v.find("a")->find("c")->as_bool());
  EXPECT_EQ(v.find("c"), nullptr);
}

TEST(Json, StructuralErrorsCarryOffsets) {
  EXPECT_NE(parse_error("[1,]").find("at byte 3"), std::string::npos);
  EXPECT_NE(parse_error("[1 2]").find("at byte 3"), std::string::npos);
  EXPECT_NE(parse_error("[1").find("end of input"), std::string::npos);
  EXPECT_NE(parse_error(R"({"a"})").find("at byte 4: expected ':'"), std::string::npos);
  EXPECT_NE(parse_error(R"({"a":1,})").find("at byte 7"), std::string::npos);
  EXPECT_NE(parse_error(R"({1:2})").find("at byte 1: expected a string key"), std::string::npos);
  EXPECT_NE(parse_error(R"({'a':1})").find("found '''"), std::string::npos);
  EXPECT_NE(parse_error(R"({"a":1 "b":2})").find("at byte 7"), std::string::npos);
}

TEST(Json, TrailingGarbageIsRejected) {
  EXPECT_TRUE(parse_ok("{}  \n").is_object());
  EXPECT_NE(parse_error("{} x").find("at byte 3: expected end of input"), std::string::npos);
  EXPECT_NE(parse_error("1 2").find("at byte 2"), std::string::npos);
  EXPECT_NE(parse_error("[1]]").find("at byte 3"), std::string::npos);
  EXPECT_NE(parse_error(std::string("{}\0", 3)).find("byte 0x00"), std::string::npos);
}

TEST(Json, DuplicateKeysAreRejected) {
  const std::string msg = parse_error(R"({"a":1,"b":2,"a":3})");
  EXPECT_NE(msg.find("at byte 13"), std::string::npos) << msg;
  EXPECT_NE(msg.find("duplicate key \"a\""), std::string::npos) << msg;
  // The first repeat in the document is reported, whatever the keys sort as.
  const std::string two = parse_error(R"({"z":1,"a":1,"z":2,"a":2})");
  EXPECT_NE(two.find("at byte 13: duplicate key \"z\""), std::string::npos) << two;
  // Keys that differ only after decoding are duplicates.
  EXPECT_NE(parse_error(R"({"A":1,"\u0041":2})").find("duplicate key \"A\""), std::string::npos);
  EXPECT_NE(parse_error(R"([{"x":{"k":1,"k":1}}])").find("at byte 13"), std::string::npos);
  // Same key in different objects is fine.
  EXPECT_TRUE(parse_ok(R"({"a":{"a":1},"b":{"a":2}})").is_object());
}

TEST(Json, ManyKeysWithOneDuplicate) {
  std::string s = "{";
  for (int i = 0; i < 5000; ++i) s += "\"k" + std::to_string(i) + "\":" + std::to_string(i) + ",";
  const std::size_t dup_at = s.size();
  s += "\"k2500\":0}";
  const std::string msg = parse_error(s);
  EXPECT_NE(msg.find("at byte " + std::to_string(dup_at)), std::string::npos) << msg;
}

TEST(Json, ValueBudget) {
  ParseOptions three;
  three.max_values = 3;
  EXPECT_TRUE(parse("[1, 2]", three).is_ok());               // the array and two numbers
  EXPECT_TRUE(parse(R"({"a": 1, "b": 2})", three).is_ok());  // keys are not values
  const Result<Value> r = parse("[1, 2, 3]", three);
  ASSERT_FALSE(r.is_ok());
  EXPECT_EQ(r.status().message(), "at byte 7: more than 3 values in the document");
  // The default admits 2^18 values and refuses one more.
  std::string big = "[0";
  for (int i = 1; i < (1 << 18) - 1; ++i) big += ",0";
  EXPECT_TRUE(parse(big + "]").is_ok());
  EXPECT_NE(parse_error(big + ",0]").find("more than 262144 values"), std::string::npos);
}

std::string nested(int depth) {
  return std::string(depth, '[') + std::string(depth, ']');
}

TEST(Json, DepthLimit) {
  EXPECT_TRUE(parse_ok(nested(64)).is_array());
  const std::string msg = parse_error(nested(65));
  EXPECT_NE(msg.find("nesting deeper than 64"), std::string::npos) << msg;
  EXPECT_NE(msg.find("at byte 64"), std::string::npos) << msg;
  // Objects count too, and a deep input far beyond the limit fails fast without recursion.
  ParseOptions two;
  two.max_depth = 2;
  EXPECT_TRUE(parse(R"({"a":[1]})", two).is_ok());
  EXPECT_NE(parse_error(R"({"a":[{}]})", two).find("at byte 6"), std::string::npos);
  EXPECT_NE(parse_error(nested(1000000)).find("nesting"), std::string::npos);
  // Scalars do not count as a level.
  ParseOptions zero;
  zero.max_depth = 0;
  EXPECT_TRUE(parse("\"s\"", zero).is_ok());
  parse_error("[]", zero);
}

}  // namespace
}  // namespace panonav::json
