// SPDX-License-Identifier: Apache-2.0
#include "assets/java_properties.hpp"

#include <algorithm>
#include <cstddef>
#include <optional>
#include <vector>

namespace panonav::scenegen {
namespace {

bool is_blank(std::uint8_t c) {
  return c == ' ' || c == '\t' || c == '\f';
}

// A physical line without its terminator (\n, \r or \r\n).
struct RawLine {
  std::size_t begin = 0, end = 0;
  int number = 0;  // 1-based
};

std::vector<RawLine> split_lines(std::span<const std::uint8_t> b) {
  std::vector<RawLine> lines;
  std::size_t start = 0;
  int number = 1;
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (b[i] != '\n' && b[i] != '\r') continue;
    lines.push_back({start, i, number++});
    if (b[i] == '\r' && i + 1 < b.size() && b[i + 1] == '\n') ++i;
    start = i + 1;
  }
  if (start < b.size()) lines.push_back({start, b.size(), number});
  return lines;
}

void append_utf8(std::string& out, std::uint32_t cp) {
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xC0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    out += static_cast<char>(0xE0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (cp >> 18));
    out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

std::optional<std::uint32_t> hex4(const std::vector<std::uint8_t>& s, std::size_t at) {
  if (at + 4 > s.size()) return std::nullopt;
  std::uint32_t v = 0;
  for (std::size_t i = at; i < at + 4; ++i) {
    const std::uint8_t c = s[i];
    int d = -1;
    if (c >= '0' && c <= '9') d = c - '0';
    if (c >= 'a' && c <= 'f') d = c - 'a' + 10;
    if (c >= 'A' && c <= 'F') d = c - 'A' + 10;
    if (d < 0) return std::nullopt;
    v = v * 16 + static_cast<std::uint32_t>(d);
  }
  return v;
}

// Unescapes s[begin, end) into UTF-8; ISO-8859-1 bytes map to the code points of equal value.
Result<std::string> unescape(const std::vector<std::uint8_t>& s, std::size_t begin, std::size_t end,
                             const std::string& where) {
  std::string out;
  std::uint32_t high = 0;  // a pending high surrogate from \uD8xx..\uDBxx
  for (std::size_t i = begin; i < end; ++i) {
    std::uint32_t cp = s[i];
    if (cp == '\\' && i + 1 < end) {
      const std::uint8_t e = s[++i];
      if (e == 'u') {
        // Java requires exactly four hex digits within the same logical line.
        std::optional<std::uint32_t> v;
        if (i + 4 < end) v = hex4(s, i + 1);
        if (!v) return invalid_argument(where + ": malformed \\uXXXX escape");
        cp = *v;
        i += 4;
      } else {
        cp = e == 't' ? '\t' : e == 'n' ? '\n' : e == 'r' ? '\r' : e == 'f' ? '\f' : e;
      }
    } else if (cp == '\\') {
      continue;  // a lone backslash at the very end stands for nothing, as in Java
    }
    if (high != 0) {
      if (cp < 0xDC00 || cp > 0xDFFF) {
        return invalid_argument(where + ": UTF-16 high surrogate without its low half");
      }
      append_utf8(out, 0x10000 + ((high - 0xD800) << 10) + (cp - 0xDC00));
      high = 0;
      continue;
    }
    if (cp >= 0xD800 && cp <= 0xDBFF) {
      high = cp;
      continue;
    }
    if (cp >= 0xDC00 && cp <= 0xDFFF) {
      return invalid_argument(where + ": UTF-16 low surrogate without its high half");
    }
    append_utf8(out, cp);
  }
  if (high != 0) return invalid_argument(where + ": UTF-16 high surrogate without its low half");
  return out;
}

// Splits one logical line (escapes still in place) into its key and value.
Status add_entry(const std::vector<std::uint8_t>& s, const std::string& where,
                 JavaProperties& props) {
  std::size_t i = 0;
  const std::size_t n = s.size();
  while (i < n && s[i] != '=' && s[i] != ':' && !is_blank(s[i])) i += s[i] == '\\' ? 2 : 1;
  const std::size_t key_end = std::min(i, n);
  bool separated = false;
  while (i < n && is_blank(s[i])) ++i;
  if (i < n && (s[i] == '=' || s[i] == ':')) {
    ++i;
    separated = true;
  }
  if (separated || i > key_end) {
    while (i < n && is_blank(s[i])) ++i;
  }
  PANONAV_ASSIGN_OR_RETURN(std::string key, unescape(s, 0, key_end, where));
  PANONAV_ASSIGN_OR_RETURN(std::string value, unescape(s, std::min(i, n), n, where));
  props.values[std::move(key)] = std::move(value);
  return Status::ok();
}

}  // namespace

Result<JavaProperties> parse_java_properties(std::span<const std::uint8_t> bytes,
                                             const std::string& name) {
  JavaProperties props;
  const std::vector<RawLine> lines = split_lines(bytes);
  std::vector<std::uint8_t> logical;
  int first_line = 0;
  bool continuing = false;
  for (const RawLine& line : lines) {
    std::size_t b = line.begin;
    while (b < line.end && is_blank(bytes[b])) ++b;
    if (!continuing) {
      // Comments and blank lines are never continued, whatever they end with.
      if (b == line.end || bytes[b] == '#' || bytes[b] == '!') continue;
      logical.clear();
      first_line = line.number;
    }
    std::size_t backslashes = 0;
    for (std::size_t e = line.end; e > b && bytes[e - 1] == '\\'; --e) ++backslashes;
    continuing = backslashes % 2 == 1;
    logical.insert(logical.end(), bytes.begin() + static_cast<std::ptrdiff_t>(b),
                   bytes.begin() + static_cast<std::ptrdiff_t>(line.end - (continuing ? 1 : 0)));
    if (continuing) continue;
    PANONAV_RETURN_IF_ERROR(add_entry(logical, name + ":" + std::to_string(first_line), props));
  }
  // A continuation on the last line continues into nothing.
  if (continuing) {
    PANONAV_RETURN_IF_ERROR(add_entry(logical, name + ":" + std::to_string(first_line), props));
  }
  return props;
}

}  // namespace panonav::scenegen
