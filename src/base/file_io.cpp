// SPDX-License-Identifier: Apache-2.0
#include "base/file_io.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <random>
#include <utility>

namespace panonav {
namespace {

std::string reason(int err) {
  return std::strerror(err);
}

const char* kind_name(mode_t mode) {
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISLNK(mode)) return "a symlink";
  return "not a regular file";
}

std::string folder_of(const std::string& path) {
  const std::size_t slash = path.rfind('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

std::string name_of(const std::string& path) {
  const std::size_t slash = path.rfind('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

}  // namespace

UniqueFd& UniqueFd::operator=(UniqueFd&& other) noexcept {
  if (this != &other) {
    reset();
    fd_ = other.release();
  }
  return *this;
}

void UniqueFd::reset() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

Result<OpenedInput> open_input(const std::string& path, std::uint64_t max_bytes, InputKind kind) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK | O_NOCTTY);
  if (fd < 0) {
    const int err = errno;
    if (err == ENOENT) return not_found(path + ": no such file");
    return io_error(path + ": cannot open: " + reason(err));
  }
  OpenedInput in;
  in.fd = UniqueFd(fd);
  struct stat st {};
  if (::fstat(fd, &st) != 0) return io_error(path + ": cannot stat: " + reason(errno));
  const bool device_ok = kind == InputKind::kRegularOrDevice && S_ISCHR(st.st_mode);
  if (!S_ISREG(st.st_mode) && !device_ok) {
    return invalid_argument(path + ": is " + kind_name(st.st_mode) + ", expected a regular file");
  }
  if (S_ISREG(st.st_mode)) {
    in.bytes = static_cast<std::uint64_t>(st.st_size);
    if (in.bytes > max_bytes) {
      return invalid_argument(path + ": " + std::to_string(in.bytes) + " bytes, more than the " +
                              std::to_string(max_bytes) + " this input may have");
    }
  }
  // Reads block as usual from here on: the non-blocking open was only to not hang in open().
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags < 0 || ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK) != 0) {
    return io_error(path + ": cannot set blocking mode: " + reason(errno));
  }
  return in;
}

Result<std::vector<std::uint8_t>> read_input_file(const std::string& path,
                                                  std::uint64_t max_bytes) {
  PANONAV_ASSIGN_OR_RETURN(OpenedInput in, open_input(path, max_bytes));
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(in.bytes));
  std::size_t have = 0;
  while (have < bytes.size()) {
    const ssize_t got = ::read(in.fd.get(), bytes.data() + have, bytes.size() - have);
    if (got < 0) {
      if (errno == EINTR) continue;
      return io_error(path + ": read failed: " + reason(errno));
    }
    if (got == 0) {
      return data_loss(path + ": shrank to " + std::to_string(have) + " bytes while being read");
    }
    have += static_cast<std::size_t>(got);
  }
  std::uint8_t probe = 0;
  const ssize_t more = ::read(in.fd.get(), &probe, 1);
  if (more > 0) return data_loss(path + ": grew while being read");
  return bytes;
}

Status check_output_path(const std::string& path, std::span<const std::string> inputs) {
  struct stat out {};
  if (::lstat(path.c_str(), &out) != 0) {
    if (errno == ENOENT) return Status::ok();
    return io_error(path + ": cannot stat: " + reason(errno));
  }
  if (S_ISLNK(out.st_mode)) {
    return invalid_argument(path + ": is a symlink; refusing to write through it");
  }
  if (!S_ISREG(out.st_mode)) {
    return invalid_argument(path + ": is " + std::string(kind_name(out.st_mode)) +
                            "; refusing to replace it");
  }
  for (const std::string& input : inputs) {
    struct stat in {};
    if (::stat(input.c_str(), &in) != 0) continue;
    if (in.st_dev == out.st_dev && in.st_ino == out.st_ino) {
      return invalid_argument(path + ": is the input " + input + "; refusing to overwrite it");
    }
  }
  return Status::ok();
}

Result<AtomicOutputFile> AtomicOutputFile::create(const std::string& path,
                                                  std::span<const std::string> inputs) {
  PANONAV_RETURN_IF_ERROR(check_output_path(path, inputs));
  std::random_device rd;
  for (int attempt = 0; attempt < 16; ++attempt) {
    const std::string temp = folder_of(path) + "/." + name_of(path) + "." +
                             std::to_string(static_cast<unsigned>(rd()) % 1000000u) + ".partial";
    const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd < 0) {
      if (errno == EEXIST) continue;
      return io_error(path + ": cannot create " + temp + ": " + reason(errno));
    }
    std::FILE* f = ::fdopen(fd, "wb");
    if (f == nullptr) {
      const int err = errno;
      ::close(fd);
      ::unlink(temp.c_str());
      return io_error(path + ": cannot open a stream: " + reason(err));
    }
    return AtomicOutputFile(path, temp, f);
  }
  return io_error(path + ": cannot find a free temporary name beside it");
}

AtomicOutputFile::AtomicOutputFile(AtomicOutputFile&& other) noexcept
    : path_(std::move(other.path_)),
      temp_(std::move(other.temp_)),
      file_(std::exchange(other.file_, nullptr)) {}

AtomicOutputFile::~AtomicOutputFile() {
  discard();
}

void AtomicOutputFile::discard() {
  if (file_ == nullptr) return;
  std::fclose(file_);
  file_ = nullptr;
  ::unlink(temp_.c_str());
}

Status AtomicOutputFile::write(std::span<const std::uint8_t> bytes) {
  if (file_ == nullptr) return failed_precondition(path_ + ": written after commit");
  if (!bytes.empty() && std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) {
    return io_error(path_ + ": write failed: " + reason(errno));
  }
  return Status::ok();
}

Status AtomicOutputFile::commit() {
  if (file_ == nullptr) return failed_precondition(path_ + ": committed twice");
  const bool flushed = std::fflush(file_) == 0 && ::fsync(::fileno(file_)) == 0;
  int err = errno;
  const bool closed = std::fclose(file_) == 0;
  if (flushed && !closed) err = errno;
  file_ = nullptr;
  if (!flushed || !closed) {
    ::unlink(temp_.c_str());
    return io_error(path_ + ": write failed: " + reason(err));
  }
  // Checked again: the name may have become a symlink while the file was written.
  if (Status s = check_output_path(path_); !s) {
    ::unlink(temp_.c_str());
    return s;
  }
  if (::rename(temp_.c_str(), path_.c_str()) != 0) {
    err = errno;
    ::unlink(temp_.c_str());
    return io_error(path_ + ": cannot rename the finished file into place: " + reason(err));
  }
  return Status::ok();
}

Status write_output_file(const std::string& path, std::span<const std::uint8_t> bytes,
                         std::span<const std::string> inputs) {
  PANONAV_ASSIGN_OR_RETURN(AtomicOutputFile out, AtomicOutputFile::create(path, inputs));
  PANONAV_RETURN_IF_ERROR(out.write(bytes));
  return out.commit();
}

Result<std::FILE*> open_append_output(const std::string& path) {
  const int fd =
      ::open(path.c_str(),
             O_WRONLY | O_APPEND | O_CREAT | O_NOFOLLOW | O_CLOEXEC | O_NONBLOCK | O_NOCTTY, 0644);
  if (fd < 0) {
    const int err = errno;
    if (err == ELOOP)
      return invalid_argument(path + ": is a symlink; refusing to write through it");
    return io_error(path + ": cannot open for appending: " + reason(err));
  }
  UniqueFd guard(fd);
  struct stat st {};
  if (::fstat(fd, &st) != 0) return io_error(path + ": cannot stat: " + reason(errno));
  if (!S_ISREG(st.st_mode)) {
    return invalid_argument(path + ": is " + std::string(kind_name(st.st_mode)) +
                            ", expected a regular file");
  }
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags < 0 || ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK) != 0) {
    return io_error(path + ": cannot set blocking mode: " + reason(errno));
  }
  std::FILE* f = ::fdopen(fd, "a");
  if (f == nullptr) return io_error(path + ": cannot open a stream: " + reason(errno));
  guard.release();
  return f;
}

}  // namespace panonav
