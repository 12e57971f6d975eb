// SPDX-License-Identifier: Apache-2.0
#include "model/file_mapping.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <limits>
#include <utility>

#include "base/file_io.hpp"

namespace panonav {
namespace {

Status os_error(const std::string& path, const char* what, int err) {
  std::string msg = path + ": " + what + ": " + std::strerror(err);
  if (err == ENOENT) return not_found(std::move(msg));
  return io_error(std::move(msg));
}

}  // namespace

Result<FileMapping> FileMapping::open(const std::string& path) {
  // Opened without blocking and typed before use: a FIFO or a device as the model is refused
  // at once instead of hanging in open() or mapping something that is not a file.
  PANONAV_ASSIGN_OR_RETURN(OpenedInput in, open_input(path, kMaxModelBytes));
  if (in.bytes == 0) return FileMapping();
  // A 32-bit target cannot map a file past 4 GiB; refuse rather than map a truncated view.
  if (in.bytes > std::numeric_limits<std::size_t>::max()) {
    return unsupported(path + ": " + std::to_string(in.bytes) +
                       " bytes is more than this platform can map");
  }
  const auto size = static_cast<std::size_t>(in.bytes);
  void* p = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE, in.fd.get(), 0);
  if (p == MAP_FAILED) return os_error(path, "cannot mmap", errno);
  return FileMapping(static_cast<const std::byte*>(p), size);
}

FileMapping::FileMapping(FileMapping&& other) noexcept
    : data_(std::exchange(other.data_, nullptr)), size_(std::exchange(other.size_, 0)) {}

FileMapping& FileMapping::operator=(FileMapping&& other) noexcept {
  if (this != &other) {
    reset();
    data_ = std::exchange(other.data_, nullptr);
    size_ = std::exchange(other.size_, 0);
  }
  return *this;
}

FileMapping::~FileMapping() {
  reset();
}

void FileMapping::reset() {
  if (data_ != nullptr) {
    // The const_cast only undoes our own view: munmap takes void*.
    ::munmap(const_cast<std::byte*>(data_), size_);
  }
  data_ = nullptr;
  size_ = 0;
}

}  // namespace panonav
