// SPDX-License-Identifier: Apache-2.0
// Whole-file reads and writes for the replay formats, with errors that name the file. Load-time
// only: both allocate.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "panonav/status.hpp"

namespace panonav::replay {

// The file's bytes. NotFound if it does not exist, IoError if it cannot be read.
Result<std::vector<std::uint8_t>> read_file_bytes(const std::string& path);

// Creates or replaces `path`. On failure nothing partial is left behind.
Status write_file_bytes(const std::string& path, std::span<const std::uint8_t> bytes);

}  // namespace panonav::replay
