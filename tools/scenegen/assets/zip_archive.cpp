// SPDX-License-Identifier: Apache-2.0
#include "assets/zip_archive.hpp"

#include <zip.h>

#include <algorithm>
#include <cctype>
#include <mutex>
#include <utility>

#include "base/file_io.hpp"

namespace panonav::scenegen {

struct ZipArchive::Handle {
  zip_t* zip = nullptr;
  std::mutex mutex;  // a zip_t keeps one read position: concurrent reads would interleave
  ~Handle() {
    if (zip != nullptr) zip_discard(zip);  // read-only: nothing to write back
  }
};

namespace {

std::string libzip_message(int code) {
  zip_error_t error;
  zip_error_init_with_code(&error, code);
  std::string message = zip_error_strerror(&error);
  zip_error_fini(&error);
  return message;
}

std::string fold_case(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

ZipArchive::ZipArchive(std::string path, std::unique_ptr<Handle> handle)
    : path_(std::move(path)), handle_(std::move(handle)) {}
ZipArchive::ZipArchive(ZipArchive&&) noexcept = default;
ZipArchive& ZipArchive::operator=(ZipArchive&&) noexcept = default;
ZipArchive::~ZipArchive() = default;

Result<ZipArchive> ZipArchive::open(const std::string& path) {
  PANONAV_ASSIGN_OR_RETURN(OpenedInput input, open_input(path, kMaxArchiveBytes));
  int code = 0;
  // zip_fdopen owns the descriptor only when it succeeds.
  zip_t* zip = zip_fdopen(input.fd.get(), 0, &code);
  if (zip == nullptr) {
    if (code == ZIP_ER_NOZIP || code == ZIP_ER_INCONS) {
      return data_loss(path + ": not a readable zip archive (" + libzip_message(code) + ")");
    }
    return io_error(path + ": " + libzip_message(code));
  }
  input.fd.release();
  auto handle = std::make_unique<Handle>();
  handle->zip = zip;
  ZipArchive archive(path, std::move(handle));

  const zip_int64_t count = zip_get_num_entries(zip, 0);
  if (count < 0) return data_loss(path + ": cannot count the entries");
  archive.names_.reserve(static_cast<std::size_t>(count));
  for (zip_int64_t i = 0; i < count; ++i) {
    const char* name = zip_get_name(zip, static_cast<zip_uint64_t>(i), ZIP_FL_ENC_GUESS);
    if (name == nullptr) {
      return data_loss(path + ": entry " + std::to_string(i) + " has no readable name");
    }
    // A second entry of the same name would be unreachable; the first one is what readers of
    // the catalogue (Java's ZipFile) see too.
    if (archive.index_.emplace(name, static_cast<std::uint64_t>(i)).second) {
      archive.names_.emplace_back(name);
      archive.folded_[fold_case(name)].emplace_back(name);
    }
  }
  return archive;
}

std::optional<std::string> ZipArchive::find_ignoring_case(const std::string& name) const {
  const auto it = folded_.find(fold_case(name));
  if (it == folded_.end() || it->second.size() != 1) return std::nullopt;
  return it->second.front();
}

Result<std::uint64_t> ZipArchive::entry_size(const std::string& name) const {
  const auto it = index_.find(name);
  if (it == index_.end()) return not_found(path_ + ": no entry '" + name + "'");
  zip_stat_t st;
  zip_stat_init(&st);
  const std::lock_guard<std::mutex> lock(handle_->mutex);
  if (zip_stat_index(handle_->zip, it->second, 0, &st) != 0 || (st.valid & ZIP_STAT_SIZE) == 0) {
    return data_loss(path_ + ": entry '" + name + "' has no readable size");
  }
  return static_cast<std::uint64_t>(st.size);
}

Result<std::vector<std::uint8_t>> ZipArchive::read(const std::string& name,
                                                   std::uint64_t max_bytes) const {
  PANONAV_ASSIGN_OR_RETURN(const std::uint64_t size, entry_size(name));
  if (size > max_bytes) {
    return invalid_argument(path_ + ": entry '" + name + "' is " + std::to_string(size) +
                            " bytes, more than the " + std::to_string(max_bytes) + " allowed");
  }
  const std::lock_guard<std::mutex> lock(handle_->mutex);
  zip_file_t* file = zip_fopen_index(handle_->zip, index_.at(name), 0);
  if (file == nullptr) {
    return data_loss(path_ + ": entry '" + name +
                     "' cannot be opened: " + zip_strerror(handle_->zip));
  }
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
  std::uint64_t done = 0;
  while (done < size) {
    const zip_int64_t n = zip_fread(file, bytes.data() + done, size - done);
    if (n <= 0) break;
    done += static_cast<std::uint64_t>(n);
  }
  // The end must come where the directory says: a further byte means it lies about the size,
  // and libzip checks the CRC only on the read that meets the end.
  zip_int64_t tail = 0;
  if (done == size) {
    std::uint8_t extra = 0;
    tail = zip_fread(file, &extra, 1);
  }
  const std::string reason = zip_file_strerror(file);
  zip_fclose(file);
  if (done != size || tail != 0) {
    return data_loss(path_ + ": entry '" + name + "' is corrupt (" +
                     (tail > 0 ? std::string("longer than its recorded size") : reason) + ")");
  }
  return bytes;
}

}  // namespace panonav::scenegen
