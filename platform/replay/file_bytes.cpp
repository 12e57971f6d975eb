// SPDX-License-Identifier: Apache-2.0
#include "replay/file_bytes.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace panonav::replay {
namespace {

Status open_error(const std::string& path, int err) {
  if (err == ENOENT) return not_found(path + ": no such file");
  return io_error(path + ": cannot open: " + std::strerror(err));
}

}  // namespace

Result<std::vector<std::uint8_t>> read_file_bytes(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return open_error(path, errno);
  std::vector<std::uint8_t> bytes;
  // Growing in chunks instead of asking for the size first also handles pipes and /proc files.
  constexpr std::size_t kChunk = std::size_t{1} << 16;
  for (;;) {
    const std::size_t have = bytes.size();
    bytes.resize(have + kChunk);
    const std::size_t got = std::fread(bytes.data() + have, 1, kChunk, f);
    bytes.resize(have + got);
    if (got < kChunk) break;
  }
  const bool failed = std::ferror(f) != 0;
  const int err = errno;
  std::fclose(f);
  if (failed) return io_error(path + ": read failed: " + std::strerror(err));
  return bytes;
}

Status write_file_bytes(const std::string& path, std::span<const std::uint8_t> bytes) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return io_error(path + ": cannot create: " + std::strerror(errno));
  const std::size_t put = bytes.empty() ? 0 : std::fwrite(bytes.data(), 1, bytes.size(), f);
  int err = errno;
  const bool wrote = put == bytes.size();
  // Buffered data reaches the disk at fclose, so a full disk may only show up here.
  const bool closed = std::fclose(f) == 0;
  if (wrote && !closed) err = errno;
  if (!wrote || !closed) {
    std::remove(path.c_str());
    return io_error(path + ": write failed: " + std::strerror(err));
  }
  return Status::ok();
}

}  // namespace panonav::replay
