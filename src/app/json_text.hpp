// SPDX-License-Identifier: Apache-2.0
// Writing JSON text by hand, as the commands' --json outputs do: a quoted string, and a parsed
// value (model/json.hpp) back on one line, for documents a command passes through.
#pragma once

#include <string>
#include <string_view>

#include "model/json.hpp"

namespace panonav::app {

// `s` (UTF-8) as a JSON string literal: quote, backslash and control bytes escaped.
std::string json_quote(std::string_view s);

// `v` on one line, members in document order, numbers exactly as they were written.
std::string json_one_line(const json::Value& v);

}  // namespace panonav::app
