// SPDX-License-Identifier: Apache-2.0
// A read-only memory mapping of a whole file, unmapped when the owner goes away. The one
// place in src/model that talks to the operating system.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "panonav/status.hpp"

namespace panonav {

class FileMapping {
 public:
  // Maps `path` read-only. An empty file gives an empty mapping (mmap cannot map 0 bytes).
  // Errors: NotFound if the path does not exist, InvalidArgument for what is not a regular
  // file (a folder, FIFO or device: refused without blocking) or is over kMaxModelBytes,
  // Unsupported for a file larger than the address space, IoError for any other refusal,
  // each naming the path and the reason.
  static Result<FileMapping> open(const std::string& path);
  // The published fp32 model is 0.46 GB; 8 GiB leaves room for far wider models and still
  // refuses a path that is clearly not a weight file before any page is mapped.
  static constexpr std::uint64_t kMaxModelBytes = std::uint64_t{8} << 30;

  FileMapping() = default;
  FileMapping(FileMapping&& other) noexcept;
  FileMapping& operator=(FileMapping&& other) noexcept;
  FileMapping(const FileMapping&) = delete;
  FileMapping& operator=(const FileMapping&) = delete;
  ~FileMapping();

  // Valid while this object lives. If another process truncates the file meanwhile, reading
  // the lost pages raises SIGBUS: a mapping cannot defend against that.
  std::span<const std::byte> bytes() const { return {data_, size_}; }

 private:
  FileMapping(const std::byte* data, std::size_t size) : data_(data), size_(size) {}
  void reset();

  const std::byte* data_ = nullptr;
  std::size_t size_ = 0;
};

}  // namespace panonav
