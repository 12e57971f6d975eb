// SPDX-License-Identifier: Apache-2.0
// The zip reader against archives written here with libzip.
#include "assets/zip_archive.hpp"

#include <gtest/gtest.h>
#include <zip.h>

#include <algorithm>
#include <fstream>
#include <string>
#include <vector>

#include "fixture_zip.hpp"

namespace panonav::scenegen {
namespace {

using testing::bytes_of;
using testing::temp_dir;
using testing::write_zip;

TEST(ZipArchive, ListsAndReadsEntries) {
  const auto dir = temp_dir("zip_list");
  const auto path = dir / "a.zip";
  ASSERT_TRUE(write_zip(path, {{"top.txt", bytes_of("hello")},
                               {"folder/Inner.OBJ", bytes_of("v 1 2 3\n")},
                               {"folder/empty", {}}}));
  Result<ZipArchive> z = ZipArchive::open(path.string());
  ASSERT_TRUE(z.is_ok()) << z.status().to_string();
  EXPECT_EQ(z->entries(),
            (std::vector<std::string>{"top.txt", "folder/Inner.OBJ", "folder/empty"}));
  EXPECT_TRUE(z->contains("top.txt"));
  EXPECT_FALSE(z->contains("Top.txt"));
  EXPECT_EQ(z->find_ignoring_case("FOLDER/inner.obj").value_or(""), "folder/Inner.OBJ");
  EXPECT_EQ(z->entry_size("top.txt").value(), 5u);

  Result<std::vector<std::uint8_t>> top = z->read("top.txt", 5);
  ASSERT_TRUE(top.is_ok()) << top.status().to_string();
  EXPECT_EQ(*top, bytes_of("hello"));
  EXPECT_EQ(z->read("folder/empty", 0).value().size(), 0u);
}

TEST(ZipArchive, CaseFoldingRefusesAmbiguousNames) {
  const auto dir = temp_dir("zip_case");
  const auto path = dir / "a.zip";
  ASSERT_TRUE(write_zip(path, {{"a.jpg", bytes_of("1")}, {"A.jpg", bytes_of("2")}}));
  Result<ZipArchive> z = ZipArchive::open(path.string());
  ASSERT_TRUE(z.is_ok());
  EXPECT_FALSE(z->find_ignoring_case("a.JPG").has_value());
}

TEST(ZipArchive, SizeBoundIsCheckedBeforeReading) {
  const auto dir = temp_dir("zip_bound");
  const auto path = dir / "a.zip";
  ASSERT_TRUE(write_zip(path, {{"big.bin", std::vector<std::uint8_t>(1000, 7)}}));
  Result<ZipArchive> z = ZipArchive::open(path.string());
  ASSERT_TRUE(z.is_ok());
  const Result<std::vector<std::uint8_t>> r = z->read("big.bin", 999);
  ASSERT_FALSE(r.is_ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(r.status().message().find(path.string()), std::string::npos);
  EXPECT_NE(r.status().message().find("big.bin"), std::string::npos);
  EXPECT_EQ(z->read("big.bin", 1000).value().size(), 1000u);
}

TEST(ZipArchive, MissingEntryNamesArchiveAndEntry) {
  const auto dir = temp_dir("zip_missing");
  const auto path = dir / "a.zip";
  ASSERT_TRUE(write_zip(path, {{"x", bytes_of("x")}}));
  Result<ZipArchive> z = ZipArchive::open(path.string());
  ASSERT_TRUE(z.is_ok());
  const auto r = z->read("nothing/here.png", 100);
  ASSERT_FALSE(r.is_ok());
  EXPECT_EQ(r.status().code(), StatusCode::kNotFound);
  EXPECT_NE(r.status().message().find("nothing/here.png"), std::string::npos);
  EXPECT_NE(r.status().message().find(path.string()), std::string::npos);
}

TEST(ZipArchive, OpenErrors) {
  const auto dir = temp_dir("zip_open");
  EXPECT_EQ(ZipArchive::open((dir / "absent.zip").string()).status().code(), StatusCode::kNotFound);
  EXPECT_EQ(ZipArchive::open(dir.string()).status().code(), StatusCode::kInvalidArgument);
  const auto text = dir / "not.zip";
  std::ofstream(text) << "this is not a zip archive, just some text long enough";
  const auto r = ZipArchive::open(text.string());
  ASSERT_FALSE(r.is_ok());
  EXPECT_EQ(r.status().code(), StatusCode::kDataLoss);
  EXPECT_NE(r.status().message().find(text.string()), std::string::npos);
}

TEST(ZipArchive, CorruptEntryIsDataLoss) {
  const auto dir = temp_dir("zip_crc");
  const auto path = dir / "a.zip";
  const std::string payload = "PAYLOAD-PAYLOAD-PAYLOAD";
  {
    // Stored, not deflated, so that the payload can be found and damaged in the file.
    int error = 0;
    zip_t* z = zip_open(path.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &error);
    ASSERT_NE(z, nullptr);
    zip_source_t* src = zip_source_buffer(z, payload.data(), payload.size(), 0);
    const zip_int64_t i = zip_file_add(z, "p.txt", src, 0);
    ASSERT_GE(i, 0);
    ASSERT_EQ(zip_set_file_compression(z, static_cast<zip_uint64_t>(i), ZIP_CM_STORE, 0), 0);
    ASSERT_EQ(zip_close(z), 0);
  }
  std::vector<std::uint8_t> file = testing::file_bytes(path);
  const auto at = std::search(file.begin(), file.end(), payload.begin(), payload.end());
  ASSERT_NE(at, file.end());
  *at = 'X';
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(file.data()), static_cast<std::streamsize>(file.size()));

  Result<ZipArchive> z = ZipArchive::open(path.string());
  ASSERT_TRUE(z.is_ok()) << z.status().to_string();
  const auto r = z->read("p.txt", 1000);
  ASSERT_FALSE(r.is_ok());
  EXPECT_EQ(r.status().code(), StatusCode::kDataLoss);
  EXPECT_NE(r.status().message().find("p.txt"), std::string::npos);
}

}  // namespace
}  // namespace panonav::scenegen
