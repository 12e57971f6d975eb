// SPDX-License-Identifier: Apache-2.0
// NumPy .npy files: depth maps, logits and network inputs exchanged with the Python tools.
// Writes version 1.0 (little-endian, C order, any rank); reads versions 1.0, 2.0 and 3.0 of
// float32 and uint8 arrays in C order. Load-time only: everything here allocates.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "panonav/status.hpp"

namespace panonav::replay {

enum class NpyDtype : std::uint8_t { kFloat32, kUint8 };

const char* npy_dtype_name(NpyDtype dtype);  // "float32", "uint8"

struct NpyArray {
  NpyDtype dtype = NpyDtype::kFloat32;
  std::vector<std::size_t> shape;  // empty for a 0-d array (one element)
  std::vector<float> f32;          // the elements in C order when dtype == kFloat32
  std::vector<std::uint8_t> u8;    // the elements in C order when dtype == kUint8

  std::size_t element_count() const;
};

// Reads `path`. Errors name the file: NotFound, DataLoss (bad magic, malformed header,
// truncated or oversized data), Unsupported (another dtype, big-endian, Fortran order).
Result<NpyArray> read_npy(const std::string& path);

// Parses the bytes of a .npy file; `name` is used in error messages.
Result<NpyArray> parse_npy(std::span<const std::uint8_t> bytes, const std::string& name);

// The bytes of a version 1.0 file for `shape` (C order) and `dtype`, header included, whose
// data part is `data` (exactly product(shape) elements' bytes).
Result<std::vector<std::uint8_t>> encode_npy(NpyDtype dtype, std::span<const std::size_t> shape,
                                             std::span<const std::uint8_t> data);

// Write `data` (product(shape) elements, C order) to `path` as a version 1.0 .npy file.
Status write_npy_f32(const std::string& path, std::span<const std::size_t> shape,
                     std::span<const float> data);
Status write_npy_u8(const std::string& path, std::span<const std::size_t> shape,
                    std::span<const std::uint8_t> data);

}  // namespace panonav::replay
