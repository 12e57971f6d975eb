// SPDX-License-Identifier: Apache-2.0
// Every file panonav reads or writes goes through these, so that the rules hold for all of
// them (docs/RELIABILITY.md): an input is opened without blocking (a FIFO with no writer or a
// device that never answers cannot hang a command), checked for its type before a byte is
// read, and bounded in size before it is read; an output is never written through a symlink
// nor onto one of the command's inputs, and replaces an existing file atomically (a temporary
// file in the same folder, renamed over the name when complete), so a failure leaves the old
// file or nothing, never half a file. Load-time only: these allocate.
#pragma once

#include <cstdint>
#include <cstdio>
#include <span>
#include <string>
#include <vector>

#include "panonav/status.hpp"

namespace panonav {

// What an input must be.
enum class InputKind : std::uint8_t {
  kRegular,          // a regular file (models, images, configurations, recordings)
  kRegularOrDevice,  // also a character device (a camera node, /dev/stdin redirected)
};

// A file descriptor that closes itself.
class UniqueFd {
 public:
  UniqueFd() = default;
  explicit UniqueFd(int fd) : fd_(fd) {}
  UniqueFd(UniqueFd&& other) noexcept : fd_(other.release()) {}
  UniqueFd& operator=(UniqueFd&& other) noexcept;
  UniqueFd(const UniqueFd&) = delete;
  UniqueFd& operator=(const UniqueFd&) = delete;
  ~UniqueFd() { reset(); }

  int get() const { return fd_; }
  bool valid() const { return fd_ >= 0; }
  int release() {
    const int fd = fd_;
    fd_ = -1;
    return fd;
  }
  void reset();

 private:
  int fd_ = -1;
};

struct OpenedInput {
  UniqueFd fd;              // blocking mode restored, close-on-exec
  std::uint64_t bytes = 0;  // the file's size (0 for a device)
};

// Opens `path` for reading: O_NONBLOCK while opening (then cleared), the type checked with
// fstat on the opened descriptor (no race with a rename), and a regular file larger than
// `max_bytes` refused before anything is read. Errors name the path and what was wrong:
// NotFound (no such file), InvalidArgument (a folder, FIFO, socket or device where a regular
// file is needed; too large), IoError (any other failure, with the system's reason).
Result<OpenedInput> open_input(const std::string& path, std::uint64_t max_bytes,
                               InputKind kind = InputKind::kRegular);

// The whole of a regular file of at most `max_bytes`, read through open_input. A file that
// changes size while it is read is DataLoss.
Result<std::vector<std::uint8_t>> read_input_file(const std::string& path, std::uint64_t max_bytes);

// Refuses to write `path` if it is a symlink (or a folder, FIFO or device), or if it is the
// same file as any of `inputs` (compared by device and inode, so another spelling of an input
// is caught too). InvalidArgument naming both; a path that does not exist yet is fine.
Status check_output_path(const std::string& path, std::span<const std::string> inputs = {});

// An output file written in full under a temporary name beside `path` and renamed over it by
// commit(). Destroyed without commit() (an error on the way), it removes the temporary file and
// leaves whatever was at `path` untouched.
class AtomicOutputFile {
 public:
  // Checks `path` with check_output_path, then creates the temporary file (O_EXCL, mode 0644
  // less the umask).
  static Result<AtomicOutputFile> create(const std::string& path,
                                         std::span<const std::string> inputs = {});

  AtomicOutputFile(AtomicOutputFile&& other) noexcept;
  AtomicOutputFile& operator=(AtomicOutputFile&&) = delete;
  AtomicOutputFile(const AtomicOutputFile&) = delete;
  AtomicOutputFile& operator=(const AtomicOutputFile&) = delete;
  ~AtomicOutputFile();

  // The stdio stream to write to (for libraries that take a FILE*, such as libpng).
  std::FILE* stream() const { return file_; }
  Status write(std::span<const std::uint8_t> bytes);
  // Flushes, syncs and renames the file into place. IoError (with the reason) if any of that
  // fails, in which case the temporary file is removed and `path` is untouched.
  Status commit();

  const std::string& path() const { return path_; }

 private:
  AtomicOutputFile(std::string path, std::string temp, std::FILE* file)
      : path_(std::move(path)), temp_(std::move(temp)), file_(file) {}
  void discard();

  std::string path_;
  std::string temp_;
  std::FILE* file_ = nullptr;
};

// Writes `bytes` to `path` through an AtomicOutputFile.
Status write_output_file(const std::string& path, std::span<const std::uint8_t> bytes,
                         std::span<const std::string> inputs = {});

// Opens `path` for appending (a log): never through a symlink (O_NOFOLLOW), only a regular
// file, created with mode 0644 if absent. The stream is line-buffered by the caller's choice.
Result<std::FILE*> open_append_output(const std::string& path);

}  // namespace panonav
