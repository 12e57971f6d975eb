// SPDX-License-Identifier: Apache-2.0
// The file rules (base/file_io.hpp) as image files meet them: a reader is bounded and typed
// before it reads (no hang on a FIFO, no endless read of /dev/zero, no huge allocation), and a
// writer never writes through a symlink or onto an input and never leaves half a file.
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <csignal>
#include <string>
#include <vector>

#include "codecs/file_bytes.hpp"
#include "codecs/image_file.hpp"
#include "scratch_dir.hpp"

namespace panonav::codecs {
namespace {

using testing::ScratchDir;

void expect_refused(const Status& s, const std::string& path, const std::string& what) {
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument) << s.to_string();
  EXPECT_EQ(s.message().rfind(path + ": ", 0), 0u) << s.message();
  EXPECT_NE(s.message().find(what), std::string::npos) << s.message();
}

TEST(ImageFileRules, DevZeroIsRefusedUnread) {
  expect_refused(read_image_file("/dev/zero").status(), "/dev/zero", "is a character device");
  expect_refused(read_file_bytes("/dev/zero").status(), "/dev/zero", "is a character device");
}

TEST(ImageFileRules, AFifoIsRefusedWithoutWaitingForAWriter) {
  ScratchDir dir;
  const std::string fifo = dir.file("frame.png");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  Status s;
  EXPECT_TRUE(testing::returns_within([&] { s = read_image_file(fifo).status(); }, fifo, 3.0))
      << "read_image_file blocked in open()";
  expect_refused(s, fifo, "is a FIFO");
}

TEST(ImageFileRules, AFolderIsRefused) {
  ScratchDir dir;
  expect_refused(read_image_file(dir.path()).status(), dir.path(), "is a folder");
}

TEST(ImageFileRules, AFileBeyondTheBoundIsRefusedUnread) {
  ScratchDir dir;
  const std::string big = dir.file("huge.jpg");
  ASSERT_TRUE(testing::make_sparse_file(big, kMaxImageFileBytes + 1));
  expect_refused(read_image_file(big).status(), big,
                 std::to_string(kMaxImageFileBytes + 1) + " bytes, more than the " +
                     std::to_string(kMaxImageFileBytes));
  // Just at the bound it is read (and then found not to be an image).
  ASSERT_EQ(::truncate(big.c_str(), 64), 0);
  EXPECT_EQ(read_image_file(big).status().code(), StatusCode::kUnsupported);
}

// A small noisy image, so that its PNG does not compress below a few KiB.
std::vector<std::uint8_t> noise_rgb(int w, int h) {
  std::vector<std::uint8_t> px(static_cast<std::size_t>(w) * h * 3);
  unsigned seed = 7;
  for (auto& b : px) {
    seed = seed * 1103515245u + 12345u;
    b = static_cast<std::uint8_t>(seed >> 23);
  }
  return px;
}

TEST(ImageFileRules, ASymlinkedOutputIsRefusedAndItsTargetUntouched) {
  ScratchDir dir;
  const std::string target = dir.file("precious.txt");
  const std::string link = dir.file("semantic.png");
  testing::write_text(target, "keep me");
  ASSERT_EQ(::symlink(target.c_str(), link.c_str()), 0);
  std::vector<std::uint8_t> px = noise_rgb(8, 4);
  expect_refused(write_png_rgb(link, {px.data(), 8, 4, 24}), link, "is a symlink");
  expect_refused(write_png_gray(link, {px.data(), 8, 4, 8}), link, "is a symlink");
  expect_refused(write_file_bytes(link, px), link, "is a symlink");
  EXPECT_EQ(testing::read_text(target), "keep me");
  EXPECT_EQ(dir.names(), (std::set<std::string>{"precious.txt", "semantic.png"}));
}

TEST(ImageFileRules, AnInputIsNeverOverwritten) {
  ScratchDir dir;
  const std::string input = dir.file("labels.png");
  std::vector<std::uint8_t> px = noise_rgb(8, 4);
  ASSERT_TRUE(write_png_rgb(input, {px.data(), 8, 4, 24}).is_ok());
  const std::string before = testing::read_text(input);
  const std::vector<std::string> inputs = {input};
  // Another spelling of the same file is caught too.
  const std::string respelled = dir.path() + "/./labels.png";
  expect_refused(write_png_rgb(respelled, {px.data(), 4, 4, 24}, inputs), respelled,
                 "is the input " + input);
  EXPECT_EQ(testing::read_text(input), before);
  ASSERT_TRUE(write_png_rgb(dir.file("plot.png"), {px.data(), 4, 4, 24}, inputs).is_ok());
}

TEST(ImageFileRules, AnExistingFileIsReplacedAtomically) {
  ScratchDir dir;
  const std::string out = dir.file("depth.png");
  const std::string old_copy = dir.file("old_depth.png");
  testing::write_text(out, "the previous run's file");
  // A second name for the old file: written in place, it would change too.
  ASSERT_EQ(::link(out.c_str(), old_copy.c_str()), 0);
  const ino_t old_inode = testing::inode_of(out);
  std::vector<std::uint8_t> px = noise_rgb(8, 4);
  ASSERT_TRUE(write_png_rgb(out, {px.data(), 8, 4, 24}).is_ok());
  EXPECT_EQ(testing::read_text(old_copy), "the previous run's file");
  EXPECT_NE(testing::inode_of(out), old_inode);
  const Result<vision::RgbImage> back = read_image_file(out);
  ASSERT_TRUE(back.is_ok()) << back.status().to_string();
  EXPECT_EQ(std::vector<std::uint8_t>(back->data(), back->data() + px.size()), px);
  EXPECT_EQ(dir.names(), (std::set<std::string>{"depth.png", "old_depth.png"}));
}

// The file size limit makes every write past it fail (EFBIG), as a full disk would.
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    old_handler_ = std::signal(SIGXFSZ, SIG_IGN);
    ::getrlimit(RLIMIT_FSIZE, &old_);
    rlimit tight = old_;
    tight.rlim_cur = bytes;
    ok_ = ::setrlimit(RLIMIT_FSIZE, &tight) == 0;
  }
  ~FileSizeLimit() {
    ::setrlimit(RLIMIT_FSIZE, &old_);
    std::signal(SIGXFSZ, old_handler_);
  }
  bool ok() const { return ok_; }

 private:
  rlimit old_{};
  void (*old_handler_)(int) = nullptr;
  bool ok_ = false;
};

TEST(ImageFileRules, AFailedWriteLeavesTheOldFileAndNoTemporary) {
  ScratchDir dir;
  const std::string out = dir.file("overlay.png");
  testing::write_text(out, "the previous run's file");
  std::vector<std::uint8_t> px = noise_rgb(128, 64);  // about 24 KiB of PNG
  Status s;
  {
    FileSizeLimit limit(4096);
    ASSERT_TRUE(limit.ok());
    s = write_png_rgb(out, {px.data(), 128, 64, 128 * 3});
  }
  EXPECT_EQ(s.code(), StatusCode::kIoError) << s.to_string();
  EXPECT_EQ(s.message().rfind(out + ": ", 0), 0u) << s.message();
  EXPECT_EQ(testing::read_text(out), "the previous run's file");
  EXPECT_EQ(dir.names(), (std::set<std::string>{"overlay.png"}));
  // With room again, the same write succeeds.
  ASSERT_TRUE(write_png_rgb(out, {px.data(), 128, 64, 128 * 3}).is_ok());
  EXPECT_EQ(dir.names(), (std::set<std::string>{"overlay.png"}));
}

}  // namespace
}  // namespace panonav::codecs
