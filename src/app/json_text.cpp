// SPDX-License-Identifier: Apache-2.0
#include "app/json_text.hpp"

#include <cstdio>

namespace panonav::app {

std::string json_quote(std::string_view s) {
  std::string out = "\"";
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += ch;
    } else if (c < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += ch;
    }
  }
  return out + "\"";
}

std::string json_one_line(const json::Value& v) {
  switch (v.kind()) {
    case json::Kind::kNull:
      return "null";
    case json::Kind::kBool:
      return v.as_bool() ? "true" : "false";
    case json::Kind::kNumber:
      return v.text();
    case json::Kind::kString:
      return json_quote(v.text());
    case json::Kind::kArray: {
      std::string out = "[";
      for (std::size_t i = 0; i < v.items().size(); ++i) {
        out += (i == 0 ? "" : ", ") + json_one_line(v.items()[i]);
      }
      return out + "]";
    }
    case json::Kind::kObject: {
      std::string out = "{";
      for (std::size_t i = 0; i < v.members().size(); ++i) {
        const json::Member& m = v.members()[i];
        out += (i == 0 ? "" : ", ") + json_quote(m.key) + ": " + json_one_line(m.value);
      }
      return out + "}";
    }
  }
  return "null";
}

}  // namespace panonav::app
