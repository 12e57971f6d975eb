// SPDX-License-Identifier: Apache-2.0
// The safetensors container: `u64 LE header length N | N bytes of JSON | data`. This layer
// checks only the container (every byte range is inside the data block, matches its dtype and
// shape, and no two tensors share bytes); model.cpp checks the tensors against the network.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "panonav/model.hpp"
#include "panonav/status.hpp"

namespace panonav {

// A header larger than this is refused before parsing: a published-size model's header is
// about 100 KiB, so a bigger length is a corrupt file, not a bigger model.
inline constexpr std::uint64_t kMaxSafetensorsHeaderBytes = std::uint64_t{100} << 20;

// Bytes per element; every DType has a fixed size.
std::size_t dtype_size(DType d);
// The DType spelled `name` in a safetensors header ("F32", "BF16", ...), if known.
std::optional<DType> dtype_from_name(std::string_view name);

struct SafetensorsFile {
  std::vector<TensorInfo> tensors;  // in header order; data points into the parsed bytes
  bool has_metadata = false;        // whether "__metadata__" was present
  std::vector<std::pair<std::string, std::string>> metadata;  // in header order

  // The metadata value under `key`, or nullptr.
  const std::string* find_metadata(std::string_view key) const;
};

// Parses and checks the container in `bytes`, which must outlive the result (tensor data
// spans point into it). `source` names the file in every error message. Errors: DataLoss for
// a truncated or inconsistent file, Unsupported for a dtype this reader does not know.
Result<SafetensorsFile> parse_safetensors(std::span<const std::byte> bytes,
                                          std::string_view source);

}  // namespace panonav
