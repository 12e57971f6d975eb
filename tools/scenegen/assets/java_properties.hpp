// SPDX-License-Identifier: Apache-2.0
// The java.util.Properties text format, which Sweet Home 3D's catalogues use: ISO-8859-1 bytes,
// '#' or '!' comment lines, "key=value", "key: value" or "key value", a line ending in an odd
// number of backslashes continued on the next (whose leading blanks are dropped), and the
// escapes \t \n \r \f \uXXXX and \<any other character> for that character. The last of
// repeated keys wins, as in Java.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>

#include "panonav/status.hpp"

namespace panonav::scenegen {

struct JavaProperties {
  std::unordered_map<std::string, std::string> values;  // keys and values in UTF-8

  // nullptr when absent.
  const std::string* find(const std::string& key) const {
    const auto it = values.find(key);
    return it == values.end() ? nullptr : &it->second;
  }
};

// `name` (the file, or "archive!entry") is used in messages. InvalidArgument, naming the line,
// for a malformed \u escape or a UTF-16 surrogate without its pair (neither has a UTF-8 form).
Result<JavaProperties> parse_java_properties(std::span<const std::uint8_t> bytes,
                                             const std::string& name);

}  // namespace panonav::scenegen
