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

namespace panonav::codecs {

enum class NpyDtype : std::uint8_t { kFloat32, kUint8 };

const char* npy_dtype_name(NpyDtype dtype);  // "float32", "uint8"

struct NpyArray {
  NpyDtype dtype = NpyDtype::kFloat32;
  std::vector<std::size_t> shape;  // empty for a 0-d array (one element)
  std::vector<float> f32;          // the elements in C order when dtype == kFloat32
  std::vector<std::uint8_t> u8;    // the elements in C order when dtype == kUint8

  std::size_t element_count() const;
};

// The largest .npy file read_npy reads unless told otherwise; a larger one is refused unread.
// 256 MiB holds 64 Mi float32 elements: a depth map at 8192 x 4096 (codecs/image_file.hpp's
// pixel limit) twice over, or 13-class logits at 2048 x 1024. What panonav writes (depth and
// logits at the network's size) is far smaller.
inline constexpr std::uint64_t kMaxNpyFileBytes = std::uint64_t{256} << 20;

// Reads `path`, a regular file of at most `max_bytes` opened without blocking (base/file_io);
// the header's shape and dtype are checked against the file's size before the array is
// allocated. Errors name the file: NotFound; InvalidArgument (a folder, FIFO or device, or a
// file larger than `max_bytes`); DataLoss (bad magic, malformed header, truncated or oversized
// data); Unsupported (another dtype, big-endian, Fortran order).
Result<NpyArray> read_npy(const std::string& path, std::uint64_t max_bytes = kMaxNpyFileBytes);

// Parses the bytes of a .npy file; `name` is used in error messages.
Result<NpyArray> parse_npy(std::span<const std::uint8_t> bytes, const std::string& name);

// The bytes of a version 1.0 file for `shape` (C order) and `dtype`, header included, whose
// data part is `data` (exactly product(shape) elements' bytes).
Result<std::vector<std::uint8_t>> encode_npy(NpyDtype dtype, std::span<const std::size_t> shape,
                                             std::span<const std::uint8_t> data);

// Write `data` (product(shape) elements, C order) to `path` as a version 1.0 .npy file,
// creating or replacing it atomically (written beside it, then renamed over it; a failure
// leaves the old file or nothing). `path` must not be a symlink (or a folder or device) nor
// one of `inputs`, the paths the command reads (InvalidArgument).
Status write_npy_f32(const std::string& path, std::span<const std::size_t> shape,
                     std::span<const float> data, std::span<const std::string> inputs = {});
Status write_npy_u8(const std::string& path, std::span<const std::size_t> shape,
                    std::span<const std::uint8_t> data, std::span<const std::string> inputs = {});

}  // namespace panonav::codecs
