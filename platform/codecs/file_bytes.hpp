// SPDX-License-Identifier: Apache-2.0
// Whole-file reads and writes for the file codecs and the replay formats, with errors that name
// the file, following base/file_io's rules. Load-time only: both allocate.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "panonav/status.hpp"

namespace panonav::codecs {

// The bound read_file_bytes applies unless told otherwise: larger than any replay input panonav
// writes or reads (an image file, a depth map, a timestamps file) is refused unread.
inline constexpr std::uint64_t kMaxReplayFileBytes = std::uint64_t{256} << 20;

// The bytes of `path`, a regular file of at most `max_bytes`, opened without blocking
// (base/file_io's read_input_file). NotFound if it does not exist; InvalidArgument, naming the
// path and what it is, for a folder, FIFO, socket or device, or a file larger than `max_bytes`;
// IoError if it cannot be read.
Result<std::vector<std::uint8_t>> read_file_bytes(const std::string& path,
                                                  std::uint64_t max_bytes = kMaxReplayFileBytes);

// Creates or replaces `path` atomically (written beside it, then renamed over it), never through
// a symlink nor onto one of `inputs`. On failure nothing partial is left behind.
Status write_file_bytes(const std::string& path, std::span<const std::uint8_t> bytes,
                        std::span<const std::string> inputs = {});

}  // namespace panonav::codecs
