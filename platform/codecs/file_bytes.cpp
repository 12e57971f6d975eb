// SPDX-License-Identifier: Apache-2.0
#include "codecs/file_bytes.hpp"

#include "base/file_io.hpp"

namespace panonav::codecs {

Result<std::vector<std::uint8_t>> read_file_bytes(const std::string& path,
                                                  std::uint64_t max_bytes) {
  return read_input_file(path, max_bytes);
}

Status write_file_bytes(const std::string& path, std::span<const std::uint8_t> bytes,
                        std::span<const std::string> inputs) {
  return write_output_file(path, bytes, inputs);
}

}  // namespace panonav::codecs
