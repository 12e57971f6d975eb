// SPDX-License-Identifier: Apache-2.0
// Read-only access to a zip file (the Sweet Home 3D catalogues and jar) through libzip. The
// archive is opened under base/file_io's rules (no blocking on a FIFO, regular files only) and
// every entry is read whole with a size bound checked before any memory is allocated. Errors
// name the archive and the entry.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "panonav/status.hpp"

namespace panonav::scenegen {

class ZipArchive {
 public:
  // Larger than any installed catalogue (Scopia.sh3f is 61 MB).
  static constexpr std::uint64_t kMaxArchiveBytes = std::uint64_t{1} << 30;

  // NotFound (no such file), InvalidArgument (not a regular file, too large), DataLoss (not a
  // zip or an inconsistent one), IoError.
  static Result<ZipArchive> open(const std::string& path);

  ZipArchive(ZipArchive&&) noexcept;
  ZipArchive& operator=(ZipArchive&&) noexcept;
  ZipArchive(const ZipArchive&) = delete;
  ZipArchive& operator=(const ZipArchive&) = delete;
  ~ZipArchive();

  const std::string& path() const { return path_; }
  // Entry names as stored (folders end with '/'), in the archive's order.
  const std::vector<std::string>& entries() const { return names_; }
  bool contains(const std::string& name) const { return index_.count(name) != 0; }
  // The stored name equal to `name` ignoring ASCII case, when exactly one is: models made on
  // Windows refer to their textures in whatever case the author typed.
  std::optional<std::string> find_ignoring_case(const std::string& name) const;
  // The uncompressed size of an entry; NotFound if absent.
  Result<std::uint64_t> entry_size(const std::string& name) const;

  // The whole uncompressed entry. NotFound if absent; InvalidArgument, before reading, if it
  // is larger than `max_bytes`; DataLoss if it is corrupt (bad CRC, short data). Safe to call
  // from several threads: reads of one archive are serialised.
  Result<std::vector<std::uint8_t>> read(const std::string& name, std::uint64_t max_bytes) const;

 private:
  struct Handle;
  ZipArchive(std::string path, std::unique_ptr<Handle> handle);

  std::string path_;
  std::unique_ptr<Handle> handle_;
  std::vector<std::string> names_;
  std::unordered_map<std::string, std::uint64_t> index_;              // name -> libzip index
  std::unordered_map<std::string, std::vector<std::string>> folded_;  // lower-case -> names
};

}  // namespace panonav::scenegen
