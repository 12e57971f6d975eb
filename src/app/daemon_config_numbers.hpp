// SPDX-License-Identifier: Apache-2.0
// How numbers are spelled in the daemon's configuration. yaml-cpp hands over a scalar's text;
// strtoll(..., 0) and strtod, used before, read "0100" as octal 64 (as YAML 1.1 does), "0x10"
// as 16 even for a distance, and "+5" or "1_000" each their own way. In a safety configuration
// an ambiguous spelling is refused with the reason, never guessed:
//   integer  -?(0|[1-9][0-9]*)          and, where a key says so, 0[xX][0-9a-fA-F]+
//   number   -?(0|[1-9][0-9]*)(\.[0-9]*)?([eE][-+]?[0-9]+)?   or   -?\.[0-9]+(exponent)?
#pragma once

#include <string_view>

namespace panonav::app {

struct ParsedInteger {
  bool ok = false;
  long long value = 0;
  // When !ok: the reason to add to the message, or "" when the text is simply not an integer
  // or does not fit a long long (the expected range says enough).
  const char* why = "";
};
// `hex`: the key also takes 0x... (can.base_id: CAN IDs are written in hex).
ParsedInteger parse_config_integer(std::string_view text, bool hex);

struct ParsedNumber {
  bool ok = false;
  double value = 0;  // finite when ok
  const char* why = "";
};
ParsedNumber parse_config_number(std::string_view text);

}  // namespace panonav::app
