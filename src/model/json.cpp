// SPDX-License-Identifier: Apache-2.0
#include "model/json.hpp"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <system_error>
#include <utility>

namespace panonav::json {

const char* kind_name(Kind k) {
  switch (k) {
    case Kind::kNull:
      return "null";
    case Kind::kBool:
      return "a boolean";
    case Kind::kNumber:
      return "a number";
    case Kind::kString:
      return "a string";
    case Kind::kArray:
      return "an array";
    case Kind::kObject:
      return "an object";
  }
  return "?";
}

// Defined here, where Member is complete.
Value::Value() = default;
Value::~Value() = default;
Value::Value(Value&&) noexcept = default;
Value& Value::operator=(Value&&) noexcept = default;
Value::Value(const Value&) = default;
Value& Value::operator=(const Value&) = default;

std::optional<std::int64_t> Value::as_int64() const {
  if (kind_ != Kind::kNumber || !integral_) return std::nullopt;
  return int_;
}

const Value* Value::find(std::string_view key) const {
  for (const Member& m : members_) {
    if (m.key == key) return &m.value;
  }
  return nullptr;
}

Value Value::make_null(std::size_t offset) {
  Value v;
  v.offset_ = offset;
  return v;
}

Value Value::make_bool(bool b, std::size_t offset) {
  Value v;
  v.kind_ = Kind::kBool;
  v.bool_ = b;
  v.offset_ = offset;
  return v;
}

Value Value::make_number(std::string lexeme, double d, bool integral, std::optional<std::int64_t> i,
                         std::size_t offset) {
  Value v;
  v.kind_ = Kind::kNumber;
  v.text_ = std::move(lexeme);
  v.number_ = d;
  v.integral_ = integral && i.has_value();
  v.int_ = i.value_or(0);
  v.offset_ = offset;
  return v;
}

Value Value::make_string(std::string s, std::size_t offset) {
  Value v;
  v.kind_ = Kind::kString;
  v.text_ = std::move(s);
  v.offset_ = offset;
  return v;
}

Value Value::make_array(std::vector<Value> items, std::size_t offset) {
  Value v;
  v.kind_ = Kind::kArray;
  v.items_ = std::move(items);
  v.offset_ = offset;
  return v;
}

Value Value::make_object(std::vector<Member> members, std::size_t offset) {
  Value v;
  v.kind_ = Kind::kObject;
  v.members_ = std::move(members);
  v.offset_ = offset;
  return v;
}

namespace {

bool is_digit(char c) {
  return c >= '0' && c <= '9';
}

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

void append_utf8(std::string& out, std::uint32_t cp) {
  if (cp < 0x80) {
    out.push_back(static_cast<char>(cp));
  } else if (cp < 0x800) {
    out.push_back(static_cast<char>(0xC0 | (cp >> 6)));
    out.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  } else if (cp < 0x10000) {
    out.push_back(static_cast<char>(0xE0 | (cp >> 12)));
    out.push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
    out.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  } else {
    out.push_back(static_cast<char>(0xF0 | (cp >> 18)));
    out.push_back(static_cast<char>(0x80 | ((cp >> 12) & 0x3F)));
    out.push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
    out.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  }
}

// Length of the well-formed UTF-8 sequence starting at s[0] (Unicode 15, table 3-7), or 0.
// Overlong forms, UTF-16 surrogates and code points above U+10FFFF are ill-formed.
std::size_t utf8_sequence_length(std::string_view s) {
  auto b = [&](std::size_t i) { return static_cast<unsigned char>(s[i]); };
  auto cont = [&](std::size_t i, unsigned lo = 0x80, unsigned hi = 0xBF) {
    return i < s.size() && b(i) >= lo && b(i) <= hi;
  };
  const unsigned c = b(0);
  if (c < 0x80) return 1;
  if (c >= 0xC2 && c <= 0xDF) return cont(1) ? 2 : 0;
  if (c == 0xE0) return cont(1, 0xA0) && cont(2) ? 3 : 0;
  if (c == 0xED) return cont(1, 0x80, 0x9F) && cont(2) ? 3 : 0;
  if (c >= 0xE1 && c <= 0xEF) return cont(1) && cont(2) ? 3 : 0;
  if (c == 0xF0) return cont(1, 0x90) && cont(2) && cont(3) ? 4 : 0;
  if (c >= 0xF1 && c <= 0xF3) return cont(1) && cont(2) && cont(3) ? 4 : 0;
  if (c == 0xF4) return cont(1, 0x80, 0x8F) && cont(2) && cont(3) ? 4 : 0;
  return 0;
}

class Parser {
 public:
  Parser(std::string_view text, ParseOptions options) : s_(text), options_(options) {}

  Result<Value> parse_document() {
    skip_whitespace();
    PANONAV_ASSIGN_OR_RETURN(Value v, parse_value(0));
    skip_whitespace();
    if (pos_ != s_.size()) return error("expected end of input after the value");
    return v;
  }

 private:
  Status error(const std::string& what) const { return error_at(pos_, what); }

  Status error_at(std::size_t at, const std::string& what) const {
    return fail_at(at, what + ", found " + describe(at));
  }

  static Status fail_at(std::size_t at, const std::string& what) {
    return invalid_argument("at byte " + std::to_string(at) + ": " + what);
  }

  std::string describe(std::size_t at) const {
    if (at >= s_.size()) return "end of input";
    const auto c = static_cast<unsigned char>(s_[at]);
    char buf[16];
    if (c >= 0x20 && c < 0x7F) {
      std::snprintf(buf, sizeof buf, "'%c'", static_cast<char>(c));
    } else {
      std::snprintf(buf, sizeof buf, "byte 0x%02X", c);
    }
    return buf;
  }

  bool at_end() const { return pos_ >= s_.size(); }
  char peek() const { return at_end() ? '\0' : s_[pos_]; }

  void skip_whitespace() {
    while (!at_end()) {
      const char c = s_[pos_];
      if (c != ' ' && c != '\t' && c != '\n' && c != '\r') break;
      ++pos_;
    }
  }

  bool consume_literal(std::string_view word) {
    if (s_.substr(pos_, word.size()) != word) return false;
    pos_ += word.size();
    return true;
  }

  Result<Value> parse_value(int depth) {
    const std::size_t start = pos_;
    if (++values_ > options_.max_values) {
      return fail_at(
          start, "more than " + std::to_string(options_.max_values) + " values in the document");
    }
    switch (peek()) {
      case '{':
        return parse_object(depth + 1);
      case '[':
        return parse_array(depth + 1);
      case '"': {
        PANONAV_ASSIGN_OR_RETURN(std::string str, parse_string());
        return Value::make_string(std::move(str), start);
      }
      case 't':
        if (consume_literal("true")) return Value::make_bool(true, start);
        break;
      case 'f':
        if (consume_literal("false")) return Value::make_bool(false, start);
        break;
      case 'n':
        if (consume_literal("null")) return Value::make_null(start);
        break;
      default:
        if (peek() == '-' || is_digit(peek())) return parse_number();
        break;
    }
    return error("expected a JSON value");
  }

  Status enter(int depth) const {
    if (depth > options_.max_depth) {
      return error("nesting deeper than " + std::to_string(options_.max_depth) + " levels");
    }
    return Status::ok();
  }

  Result<Value> parse_array(int depth) {
    PANONAV_RETURN_IF_ERROR(enter(depth));
    const std::size_t start = pos_++;
    std::vector<Value> items;
    skip_whitespace();
    if (peek() == ']') {
      ++pos_;
      return Value::make_array(std::move(items), start);
    }
    for (;;) {
      skip_whitespace();
      PANONAV_ASSIGN_OR_RETURN(Value v, parse_value(depth));
      items.push_back(std::move(v));
      skip_whitespace();
      if (peek() == ',') {
        ++pos_;
        continue;
      }
      if (peek() == ']') {
        ++pos_;
        return Value::make_array(std::move(items), start);
      }
      return error("expected ',' or ']' in array");
    }
  }

  Result<Value> parse_object(int depth) {
    PANONAV_RETURN_IF_ERROR(enter(depth));
    const std::size_t start = pos_++;
    std::vector<Member> members;
    skip_whitespace();
    if (peek() == '}') {
      ++pos_;
      return Value::make_object(std::move(members), start);
    }
    for (;;) {
      skip_whitespace();
      if (peek() != '"') return error("expected a string key in object");
      Member m;
      m.key_offset = pos_;
      PANONAV_ASSIGN_OR_RETURN(m.key, parse_string());
      skip_whitespace();
      if (peek() != ':') return error("expected ':' after object key");
      ++pos_;
      skip_whitespace();
      PANONAV_ASSIGN_OR_RETURN(m.value, parse_value(depth));
      members.push_back(std::move(m));
      skip_whitespace();
      if (peek() == ',') {
        ++pos_;
        continue;
      }
      if (peek() == '}') {
        ++pos_;
        break;
      }
      return error("expected ',' or '}' in object");
    }
    PANONAV_RETURN_IF_ERROR(check_unique_keys(members));
    return Value::make_object(std::move(members), start);
  }

  // Sorting keeps this O(n log n): a safetensors header may hold thousands of keys.
  Status check_unique_keys(const std::vector<Member>& members) const {
    std::vector<const Member*> sorted;
    sorted.reserve(members.size());
    for (const Member& m : members) sorted.push_back(&m);
    std::sort(sorted.begin(), sorted.end(), [](const Member* a, const Member* b) {
      if (a->key != b->key) return a->key < b->key;
      return a->key_offset < b->key_offset;
    });
    const Member* first_repeat = nullptr;
    for (std::size_t i = 1; i < sorted.size(); ++i) {
      if (sorted[i]->key != sorted[i - 1]->key) continue;
      if (first_repeat == nullptr || sorted[i]->key_offset < first_repeat->key_offset) {
        first_repeat = sorted[i];
      }
    }
    if (first_repeat == nullptr) return Status::ok();
    return fail_at(first_repeat->key_offset,
                   "duplicate key \"" + first_repeat->key + "\" in object");
  }

  Result<std::uint32_t> parse_hex4() {
    if (pos_ + 4 > s_.size()) return error("expected 4 hex digits after \\u");
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) {
      const int h = hex_value(s_[pos_]);
      if (h < 0) return error("expected 4 hex digits after \\u");
      v = v * 16 + static_cast<std::uint32_t>(h);
      ++pos_;
    }
    return v;
  }

  // At a backslash-u escape (pos_ on the 'u'); decodes a whole surrogate pair if present.
  Result<std::uint32_t> parse_unicode_escape() {
    const std::size_t escape_start = pos_ - 1;
    ++pos_;
    PANONAV_ASSIGN_OR_RETURN(std::uint32_t cp, parse_hex4());
    if (cp >= 0xDC00 && cp <= 0xDFFF) {
      return fail_at(escape_start, "lone low surrogate \\u" +
                                       std::string(s_.substr(escape_start + 2, 4)) +
                                       " (expected a high surrogate before it)");
    }
    if (cp < 0xD800 || cp > 0xDBFF) return cp;
    if (s_.substr(pos_, 2) != "\\u") {
      return error("expected \\u low surrogate after high surrogate \\u" +
                   std::string(s_.substr(escape_start + 2, 4)));
    }
    pos_ += 2;
    const std::size_t low_at = pos_;
    PANONAV_ASSIGN_OR_RETURN(std::uint32_t low, parse_hex4());
    if (low < 0xDC00 || low > 0xDFFF) {
      return fail_at(low_at - 2,
                     "expected a low surrogate (\\uDC00..\\uDFFF) after high "
                     "surrogate, found \\u" +
                         std::string(s_.substr(low_at, 4)));
    }
    return 0x10000 + ((cp - 0xD800) << 10) + (low - 0xDC00);
  }

  Result<std::string> parse_string() {
    ++pos_;  // opening quote
    std::string out;
    for (;;) {
      if (at_end()) return error("expected '\"' to close the string");
      const auto c = static_cast<unsigned char>(s_[pos_]);
      if (c == '"') {
        ++pos_;
        return out;
      }
      if (c < 0x20) return error("expected an escape for a control character in string");
      if (c == '\\') {
        ++pos_;
        const char e = peek();
        char plain = 0;
        switch (e) {
          case '"':
            plain = '"';
            break;
          case '\\':
            plain = '\\';
            break;
          case '/':
            plain = '/';
            break;
          case 'b':
            plain = '\b';
            break;
          case 'f':
            plain = '\f';
            break;
          case 'n':
            plain = '\n';
            break;
          case 'r':
            plain = '\r';
            break;
          case 't':
            plain = '\t';
            break;
          case 'u': {
            PANONAV_ASSIGN_OR_RETURN(std::uint32_t cp, parse_unicode_escape());
            append_utf8(out, cp);
            continue;
          }
          default:
            return error("expected one of \" \\ / b f n r t u after '\\'");
        }
        out.push_back(plain);
        ++pos_;
        continue;
      }
      const std::size_t n = utf8_sequence_length(s_.substr(pos_));
      if (n == 0) return error("expected valid UTF-8 in string");
      out.append(s_.substr(pos_, n));
      pos_ += n;
    }
  }

  Result<Value> parse_number() {
    const std::size_t start = pos_;
    bool integral = true;
    if (peek() == '-') ++pos_;
    if (peek() == '0') {
      ++pos_;
    } else if (is_digit(peek())) {
      while (is_digit(peek())) ++pos_;
    } else {
      return error("expected a digit in number");
    }
    if (peek() == '.') {
      integral = false;
      ++pos_;
      if (!is_digit(peek())) return error("expected a digit after '.' in number");
      while (is_digit(peek())) ++pos_;
    }
    if (peek() == 'e' || peek() == 'E') {
      integral = false;
      ++pos_;
      if (peek() == '+' || peek() == '-') ++pos_;
      if (!is_digit(peek())) return error("expected a digit in the exponent");
      while (is_digit(peek())) ++pos_;
    }
    const std::string_view lexeme = s_.substr(start, pos_ - start);
    const char* first = lexeme.data();
    const char* last = first + lexeme.size();

    double d = 0.0;
    const auto dr = std::from_chars(first, last, d);
    if (dr.ec != std::errc() || dr.ptr != last) {
      return fail_at(start, "number " + std::string(lexeme) + " is outside the range of double");
    }
    std::optional<std::int64_t> i;
    if (integral) {
      std::int64_t v = 0;
      const auto ir = std::from_chars(first, last, v);
      if (ir.ec == std::errc() && ir.ptr == last) i = v;
    }
    return Value::make_number(std::string(lexeme), d, integral, i, start);
  }

  std::string_view s_;
  ParseOptions options_;
  std::size_t pos_ = 0;
  std::size_t values_ = 0;
};

}  // namespace

Result<Value> parse(std::string_view text, ParseOptions options) {
  return Parser(text, options).parse_document();
}

}  // namespace panonav::json
