// SPDX-License-Identifier: Apache-2.0
// The free-space options as a text file: `key = value` lines, `#` comments, blank lines. Every
// key is optional (the default stands) but may appear once; an unknown key, a repeated key or a
// value that does not parse or is out of range is an error naming the file, line and key.
// Angles are in degrees in the file. docs/SECTORS.md lists the keys.
#pragma once

#include <string>
#include <string_view>

#include "nav/free_space_options.hpp"
#include "panonav/status.hpp"

namespace panonav::nav {

// Parses `text`; `name` (usually the path) is used in error messages.
Result<FreeSpaceOptions> parse_free_space_config(std::string_view text, const std::string& name);

// Reads and parses the file at `path`.
Result<FreeSpaceOptions> read_free_space_config(const std::string& path);

}  // namespace panonav::nav
