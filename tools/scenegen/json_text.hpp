// SPDX-License-Identifier: Apache-2.0
// Builds JSON text with fixed number formats, so that the same scene always gives the same bytes.
#pragma once

#include <cinttypes>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

namespace panonav::scenegen {

// Appends piece by piece: GCC 12 reports a false -Wrestrict on chained std::string operator+.
class JsonText {
 public:
  JsonText& operator<<(std::string_view s) {
    text_.append(s);
    return *this;
  }
  JsonText& operator<<(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6f", v);
    text_.append(buf);
    return *this;
  }
  JsonText& operator<<(std::uint64_t v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%" PRIu64, v);
    text_.append(buf);
    return *this;
  }
  std::string take() { return std::move(text_); }

 private:
  std::string text_;
};

inline std::uint64_t u(std::size_t v) {
  return static_cast<std::uint64_t>(v);
}
inline std::uint64_t u(int v) {
  return static_cast<std::uint64_t>(v);
}

// A JSON string literal of `s` (quotes, backslashes and control characters escaped).
inline std::string json_quote(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(c));
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

}  // namespace panonav::scenegen
