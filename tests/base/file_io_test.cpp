// SPDX-License-Identifier: Apache-2.0
// The file rules: inputs typed, bounded and opened without blocking; outputs never through a
// symlink or onto an input, replaced atomically.
#include "base/file_io.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace panonav {
namespace {

namespace fs = std::filesystem;

class FileIoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/panonav_file_io_XXXXXX";
    ASSERT_NE(::mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string path(const std::string& name) const { return dir_ + "/" + name; }
  void put(const std::string& name, const std::string& text) const {
    std::ofstream(path(name), std::ios::binary) << text;
  }
  std::string get(const std::string& name) const {
    std::ifstream in(path(name), std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }
  // Names in the folder: a failed write must leave no temporary file behind.
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir_)) out.push_back(e.path().filename());
    std::sort(out.begin(), out.end());
    return out;
  }

  std::string dir_;
};

TEST_F(FileIoTest, ReadsARegularFileWithinItsBound) {
  put("a", "hello");
  auto bytes = read_input_file(path("a"), 5);
  ASSERT_TRUE(bytes.is_ok()) << bytes.status().to_string();
  EXPECT_EQ(std::string(bytes->begin(), bytes->end()), "hello");
}

TEST_F(FileIoTest, RefusesAFileOverItsBoundBeforeReading) {
  put("a", "hello!");
  auto bytes = read_input_file(path("a"), 5);
  ASSERT_FALSE(bytes.is_ok());
  EXPECT_EQ(bytes.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(bytes.status().message().find("6 bytes, more than the 5"), std::string::npos)
      << bytes.status().message();
}

TEST_F(FileIoTest, AFifoIsRefusedAtOnceNotWaitedOn) {
  ASSERT_EQ(::mkfifo(path("f").c_str(), 0600), 0);
  const auto t0 = std::chrono::steady_clock::now();
  auto bytes = read_input_file(path("f"), 1 << 20);
  const auto waited = std::chrono::steady_clock::now() - t0;
  ASSERT_FALSE(bytes.is_ok());
  EXPECT_NE(bytes.status().message().find("is a FIFO, expected a regular file"), std::string::npos)
      << bytes.status().message();
  EXPECT_LT(waited, std::chrono::seconds(5));
}

TEST_F(FileIoTest, AFolderAndADeviceAreRefusedByType) {
  auto folder = read_input_file(dir_, 1 << 20);
  ASSERT_FALSE(folder.is_ok());
  EXPECT_NE(folder.status().message().find("is a folder"), std::string::npos);
  auto zero = read_input_file("/dev/zero", 1 << 20);
  ASSERT_FALSE(zero.is_ok());
  EXPECT_NE(zero.status().message().find("is a character device"), std::string::npos);
  auto dev = open_input("/dev/null", 1 << 20, InputKind::kRegularOrDevice);
  EXPECT_TRUE(dev.is_ok()) << dev.status().to_string();
}

TEST_F(FileIoTest, MissingInputIsNotFound) {
  auto bytes = read_input_file(path("nope"), 10);
  ASSERT_FALSE(bytes.is_ok());
  EXPECT_EQ(bytes.status().code(), StatusCode::kNotFound);
  EXPECT_NE(bytes.status().message().find(path("nope")), std::string::npos);
}

TEST_F(FileIoTest, OutputReplacesAnExistingFileWhole) {
  put("out", "old contents");
  const std::string text = "new";
  ASSERT_TRUE(write_output_file(path("out"),
                                {reinterpret_cast<const std::uint8_t*>(text.data()), text.size()}));
  EXPECT_EQ(get("out"), "new");
  EXPECT_EQ(names(), std::vector<std::string>{"out"});
}

TEST_F(FileIoTest, UncommittedOutputLeavesTheOldFileAndNoTemporary) {
  put("out", "old");
  {
    auto out = AtomicOutputFile::create(path("out"));
    ASSERT_TRUE(out.is_ok());
    const std::string text = "half";
    ASSERT_TRUE(out->write({reinterpret_cast<const std::uint8_t*>(text.data()), text.size()}));
  }  // no commit: an error on the way
  EXPECT_EQ(get("out"), "old");
  EXPECT_EQ(names(), std::vector<std::string>{"out"});
}

TEST_F(FileIoTest, NeverWritesThroughASymlink) {
  put("target", "precious");
  ASSERT_EQ(::symlink(path("target").c_str(), path("link").c_str()), 0);
  const std::uint8_t x = 1;
  const Status s = write_output_file(path("link"), {&x, 1});
  ASSERT_FALSE(s.is_ok());
  EXPECT_NE(s.message().find("is a symlink"), std::string::npos) << s.message();
  EXPECT_EQ(get("target"), "precious");
  auto log = open_append_output(path("link"));
  ASSERT_FALSE(log.is_ok());
  EXPECT_NE(log.status().message().find("is a symlink"), std::string::npos);
  EXPECT_EQ(get("target"), "precious");
}

TEST_F(FileIoTest, NeverWritesOntoAnInputUnderAnyName) {
  put("labels.png", "input");
  const std::vector<std::string> inputs = {dir_ + "/./labels.png"};
  const std::uint8_t x = 1;
  const Status s = write_output_file(path("labels.png"), {&x, 1}, inputs);
  ASSERT_FALSE(s.is_ok());
  EXPECT_NE(s.message().find("is the input"), std::string::npos) << s.message();
  EXPECT_EQ(get("labels.png"), "input");
  // A hard link is the same file too.
  ASSERT_EQ(::link(path("labels.png").c_str(), path("alias.png").c_str()), 0);
  EXPECT_FALSE(write_output_file(path("alias.png"), {&x, 1}, inputs).is_ok());
}

TEST_F(FileIoTest, AppendCreatesAndAppends) {
  for (const char* line : {"a\n", "b\n"}) {
    auto f = open_append_output(path("log"));
    ASSERT_TRUE(f.is_ok()) << f.status().to_string();
    std::fputs(line, *f);
    std::fclose(*f);
  }
  EXPECT_EQ(get("log"), "a\nb\n");
}

}  // namespace
}  // namespace panonav
