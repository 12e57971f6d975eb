// SPDX-License-Identifier: Apache-2.0
#include "app/daemon_config_numbers.hpp"

#include <charconv>
#include <cmath>
#include <system_error>

namespace panonav::app {
namespace {

constexpr const char* kPlus = "'+' is not taken: write the value without it";
constexpr const char* kOctal =
    "a leading zero is refused: YAML 1.1 reads such a number as octal (0100 is 64)";
constexpr const char* kHexInteger = "hexadecimal is taken only where a key says so (can.base_id)";
constexpr const char* kHexNumber = "hexadecimal is not taken for a number";
constexpr const char* kDigits = "an integer is written in decimal digits only";

bool is_digit(char c) {
  return c >= '0' && c <= '9';
}

bool is_hex_digit(char c) {
  return is_digit(c) || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F');
}

bool has_hex_prefix(std::string_view t) {
  return t.size() >= 2 && t[0] == '0' && (t[1] == 'x' || t[1] == 'X');
}

// The length of the run of decimal digits at `t`'s start.
std::size_t digits_at(std::string_view t) {
  std::size_t n = 0;
  while (n < t.size() && is_digit(t[n])) ++n;
  return n;
}

}  // namespace

ParsedInteger parse_config_integer(std::string_view text, bool hex) {
  ParsedInteger r;
  if (!text.empty() && text[0] == '+') {
    r.why = kPlus;
    return r;
  }
  if (hex && has_hex_prefix(text)) {
    const std::string_view digits = text.substr(2);
    if (digits.empty()) {
      r.why = kDigits;
      return r;
    }
    for (char c : digits) {
      if (!is_hex_digit(c)) {
        r.why = kDigits;
        return r;
      }
    }
    const auto [end, ec] =
        std::from_chars(digits.data(), digits.data() + digits.size(), r.value, 16);
    r.ok = ec == std::errc() && end == digits.data() + digits.size();
    return r;
  }
  const std::string_view body = !text.empty() && text[0] == '-' ? text.substr(1) : text;
  if (has_hex_prefix(body)) {
    r.why = hex && body.size() != text.size() ? kDigits : kHexInteger;
    return r;
  }
  const std::size_t n = digits_at(body);
  if (n == 0 || n != body.size()) {
    // Something number-like (1.5, 1e3, 1_000) gets the reason; "x" is just not an integer.
    if (!body.empty() && (is_digit(body[0]) || body[0] == '.')) r.why = kDigits;
    return r;
  }
  if (n > 1 && body[0] == '0') {
    r.why = kOctal;
    return r;
  }
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), r.value, 10);
  r.ok = ec == std::errc() && end == text.data() + text.size();
  return r;
}

ParsedNumber parse_config_number(std::string_view text) {
  ParsedNumber r;
  if (!text.empty() && text[0] == '+') {
    r.why = kPlus;
    return r;
  }
  const std::string_view body = !text.empty() && text[0] == '-' ? text.substr(1) : text;
  if (has_hex_prefix(body)) {
    r.why = kHexNumber;
    return r;
  }
  std::size_t i = digits_at(body);
  const std::size_t int_digits = i;
  if (int_digits > 1 && body[0] == '0') {
    r.why = kOctal;
    return r;
  }
  std::size_t frac_digits = 0;
  if (i < body.size() && body[i] == '.') {
    ++i;
    frac_digits = digits_at(body.substr(i));
    i += frac_digits;
  }
  if (int_digits == 0 && frac_digits == 0) return r;
  if (i < body.size() && (body[i] == 'e' || body[i] == 'E')) {
    ++i;
    if (i < body.size() && (body[i] == '+' || body[i] == '-')) ++i;
    const std::size_t exp_digits = digits_at(body.substr(i));
    if (exp_digits == 0) return r;
    i += exp_digits;
  }
  if (i != body.size()) return r;
  const auto [end, ec] =
      std::from_chars(text.data(), text.data() + text.size(), r.value, std::chars_format::general);
  r.ok = ec == std::errc() && end == text.data() + text.size() && std::isfinite(r.value);
  return r;
}

}  // namespace panonav::app
