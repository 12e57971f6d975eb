// SPDX-License-Identifier: Apache-2.0
// The timestamps file of a replay folder: one capture time per frame, in nanoseconds, one
// decimal integer per line, strictly increasing. The parser is strict (no signs, spaces,
// comments, empty lines or carriage returns) and its errors name the file and the line, so a
// hand-edited file fails loudly instead of pacing the replay wrongly. Load-time only.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "panonav/status.hpp"

namespace panonav::replay {

// `name` starts each error message ("name:LINE: ...").
Result<std::vector<std::int64_t>> parse_timestamps(std::string_view text, const std::string& name);

Result<std::vector<std::int64_t>> read_timestamps_file(const std::string& path);

}  // namespace panonav::replay
