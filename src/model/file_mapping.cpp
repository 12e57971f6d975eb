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

namespace panonav {
namespace {

Status os_error(const std::string& path, const char* what, int err) {
  std::string msg = path + ": " + what + ": " + std::strerror(err);
  if (err == ENOENT) return not_found(std::move(msg));
  return io_error(std::move(msg));
}

// Closes the descriptor on every path out of open(); the mapping does not need it.
class FdCloser {
 public:
  explicit FdCloser(int fd) : fd_(fd) {}
  ~FdCloser() { ::close(fd_); }
  FdCloser(const FdCloser&) = delete;
  FdCloser& operator=(const FdCloser&) = delete;

 private:
  int fd_;
};

}  // namespace

Result<FileMapping> FileMapping::open(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return os_error(path, "cannot open", errno);
  const FdCloser closer(fd);

  struct stat st {};
  if (::fstat(fd, &st) != 0) return os_error(path, "cannot stat", errno);
  if (!S_ISREG(st.st_mode)) return io_error(path + ": not a regular file");
  if (st.st_size == 0) return FileMapping();

  // A 32-bit target cannot map a file past 4 GiB; refuse rather than map a truncated view.
  if (static_cast<std::uintmax_t>(st.st_size) > std::numeric_limits<std::size_t>::max()) {
    return unsupported(path + ": " + std::to_string(st.st_size) +
                       " bytes is more than this platform can map");
  }
  const auto size = static_cast<std::size_t>(st.st_size);
  void* p = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0);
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
