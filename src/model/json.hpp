// SPDX-License-Identifier: Apache-2.0
// A strict JSON (RFC 8259) reader for load-time documents: the safetensors header and the
// configuration stored in its metadata. Strict because a weight file that a lenient reader
// would accept with a guess is a file we would run wrongly: duplicate keys, trailing bytes,
// invalid UTF-8, lone surrogates and non-JSON numbers are all errors, each with a byte offset.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "panonav/status.hpp"

namespace panonav::json {

enum class Kind : std::uint8_t { kNull, kBool, kNumber, kString, kArray, kObject };
const char* kind_name(Kind k);

struct Member;

// One parsed value. Object members keep their order in the document.
class Value {
 public:
  Value();
  ~Value();
  Value(Value&&) noexcept;
  Value& operator=(Value&&) noexcept;
  Value(const Value&);
  Value& operator=(const Value&);

  Kind kind() const { return kind_; }
  bool is_null() const { return kind_ == Kind::kNull; }
  bool is_bool() const { return kind_ == Kind::kBool; }
  bool is_number() const { return kind_ == Kind::kNumber; }
  bool is_string() const { return kind_ == Kind::kString; }
  bool is_array() const { return kind_ == Kind::kArray; }
  bool is_object() const { return kind_ == Kind::kObject; }

  // Byte offset in the parsed text where this value starts (for error messages).
  std::size_t offset() const { return offset_; }

  bool as_bool() const { return bool_; }
  // For strings: the decoded UTF-8 text. For numbers: the number exactly as written.
  const std::string& text() const { return text_; }
  // Numbers: the nearest double (always finite).
  double as_double() const { return number_; }
  // Numbers written without fraction or exponent that fit in int64 (so "3" but not "3.0",
  // "3e0" or "9223372036854775808"). Offsets and shapes need the exact value, not a double.
  std::optional<std::int64_t> as_int64() const;

  const std::vector<Value>& items() const { return items_; }
  const std::vector<Member>& members() const { return members_; }
  // The member named `key`, or nullptr; linear, meant for small objects.
  const Value* find(std::string_view key) const;

  // Construction, for the parser.
  static Value make_null(std::size_t offset);
  static Value make_bool(bool b, std::size_t offset);
  static Value make_number(std::string lexeme, double d, bool integral,
                           std::optional<std::int64_t> i, std::size_t offset);
  static Value make_string(std::string s, std::size_t offset);
  static Value make_array(std::vector<Value> items, std::size_t offset);
  static Value make_object(std::vector<Member> members, std::size_t offset);

 private:
  Kind kind_ = Kind::kNull;
  bool bool_ = false;
  bool integral_ = false;
  std::int64_t int_ = 0;
  double number_ = 0.0;
  std::size_t offset_ = 0;
  std::string text_;
  std::vector<Value> items_;
  std::vector<Member> members_;
};

struct Member {
  std::string key;
  std::size_t key_offset = 0;
  Value value;
};

struct ParseOptions {
  // Arrays and objects nested deeper than this are refused; keeps recursion bounded.
  int max_depth = 64;
  // Documents with more values than this are refused: a value costs about a hundred bytes
  // parsed, so a 100 MiB input of "0," would otherwise take gigabytes. A published-size
  // safetensors header holds about 11 000 values.
  std::size_t max_values = std::size_t{1} << 18;
};

// Parses exactly one JSON value, optionally surrounded by whitespace. Errors are
// InvalidArgument with the message "at byte N: what was expected, what was found".
Result<Value> parse(std::string_view text, ParseOptions options = {});

}  // namespace panonav::json
