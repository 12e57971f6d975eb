// SPDX-License-Identifier: Apache-2.0
// Test fixtures written at run time (nothing binary is committed): zip archives made with
// libzip, PNG textures made with the project's codec, and a temporary folder per test.
#pragma once

#include <unistd.h>
#include <zip.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include "codecs/image_file.hpp"
#include "vision/image.hpp"

namespace panonav::scenegen::testing {

namespace fs = std::filesystem;

// One folder per test name and process: ctest runs tests in parallel.
inline fs::path temp_dir(const std::string& name) {
  const fs::path p =
      fs::temp_directory_path() / ("scenegen_assets_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

inline std::vector<std::uint8_t> bytes_of(const std::string& s) {
  return {s.begin(), s.end()};
}

inline std::vector<std::uint8_t> file_bytes(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

using ZipContents = std::vector<std::pair<std::string, std::vector<std::uint8_t>>>;

// Writes `entries` (name, bytes) as a zip at `path`; false on any libzip failure.
inline bool write_zip(const fs::path& path, const ZipContents& entries) {
  int error = 0;
  zip_t* z = zip_open(path.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &error);
  if (z == nullptr) return false;
  for (const auto& [name, data] : entries) {
    // The buffers outlive zip_close, which is when libzip reads them.
    zip_source_t* src = zip_source_buffer(z, data.data(), data.size(), 0);
    if (src == nullptr || zip_file_add(z, name.c_str(), src, ZIP_FL_ENC_UTF_8) < 0) {
      if (src != nullptr) zip_source_free(src);
      zip_discard(z);
      return false;
    }
  }
  return zip_close(z) == 0;
}

// A PNG of `width` x `height` RGB pixels (rows top to bottom), as bytes.
inline std::vector<std::uint8_t> png_bytes(const fs::path& dir, int width, int height,
                                           const std::vector<std::uint8_t>& rgb) {
  const fs::path file = dir / "texture.png";
  const vision::ImageView view{rgb.data(), width, height, static_cast<std::size_t>(width) * 3};
  if (!codecs::write_png_rgb(file.string(), view).is_ok()) return {};
  return file_bytes(file);
}

}  // namespace panonav::scenegen::testing
