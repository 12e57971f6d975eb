// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: arbitrary bytes as JSON, and as a configuration document. Checks that
// errors point inside the input and that what parses is well formed (depth within the limit,
// strings valid UTF-8, integers consistent with their doubles).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "model/json.hpp"
#include "panonav/model.hpp"

namespace {

void check(bool ok) {
  if (!ok) std::abort();
}

// Strict UTF-8 (no overlongs, surrogates or code points past U+10FFFF), checked here by a
// decoder independent of the parser's own.
bool valid_utf8(std::string_view s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    std::size_t n = 0;
    std::uint32_t cp = 0;
    if (c < 0x80) {
      n = 1;
      cp = c;
    } else if ((c & 0xE0) == 0xC0) {
      n = 2;
      cp = c & 0x1F;
    } else if ((c & 0xF0) == 0xE0) {
      n = 3;
      cp = c & 0x0F;
    } else if ((c & 0xF8) == 0xF0) {
      n = 4;
      cp = c & 0x07;
    } else {
      return false;
    }
    if (i + n > s.size()) return false;
    for (std::size_t k = 1; k < n; ++k) {
      const auto cc = static_cast<unsigned char>(s[i + k]);
      if ((cc & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (cc & 0x3F);
    }
    const std::uint32_t min_for_length[5] = {0, 0, 0x80, 0x800, 0x10000};
    if (cp < min_for_length[n] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return false;
    i += n;
  }
  return true;
}

void check_value(const panonav::json::Value& v, int depth, std::size_t size) {
  using panonav::json::Kind;
  check(v.offset() < size);
  switch (v.kind()) {
    case Kind::kString:
      check(valid_utf8(v.text()));
      break;
    case Kind::kNumber:
      if (v.as_int64()) check(static_cast<double>(*v.as_int64()) == v.as_double());
      break;
    case Kind::kArray:
      check(depth + 1 <= 64);
      for (const auto& item : v.items()) check_value(item, depth + 1, size);
      break;
    case Kind::kObject:
      check(depth + 1 <= 64);
      for (const auto& m : v.members()) {
        check(valid_utf8(m.key));
        check(m.key_offset < size);
        check_value(m.value, depth + 1, size);
      }
      break;
    default:
      break;
  }
}

// "at byte N: ..." with N no further than the end of the input.
void check_error_offset(const std::string& message, std::size_t size) {
  constexpr std::string_view kPrefix = "at byte ";
  const std::size_t at = message.find(kPrefix);
  check(at != std::string::npos);
  const std::size_t offset = std::strtoull(message.c_str() + at + kPrefix.size(), nullptr, 10);
  check(offset <= size);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  panonav::Result<panonav::json::Value> r = panonav::json::parse(text);
  if (r.is_ok()) {
    check_value(*r, 0, size);
  } else {
    check(r.status().code() == panonav::StatusCode::kInvalidArgument);
    check_error_offset(r.status().message(), size);
  }
  panonav::Result<panonav::FredsnetConfig> c = panonav::parse_fredsnet_config(text);
  if (c.is_ok()) {
    check(r.is_ok());
    check(c->num_classes >= 1 && c->num_classes <= 255);
    check(c->class_names.size() == static_cast<std::size_t>(c->num_classes));
    check(c->stem_width > 0 && c->stem_width % 4 == 0);
    check(c->input_h % 32 == 0 && c->input_w % 32 == 0);
    check(c->std[0] > 0 && c->std[1] > 0 && c->std[2] > 0);
    check(!panonav::expected_tensors(*c).empty());
  } else {
    check(!c.status().message().empty());
  }
  return 0;
}
