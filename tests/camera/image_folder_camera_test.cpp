// SPDX-License-Identifier: Apache-2.0
// Folder replay: frames in name order with their exact pixels, timestamps from the file or the
// frame rate, looping, and the errors for a mixed-size folder, a miscounted timestamps file and
// a folder without frames.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "codecs/image_file.hpp"
#include "replay/image_folder_camera.hpp"

namespace panonav::replay {
namespace {

namespace fs = std::filesystem;
using std::chrono::milliseconds;

// A fresh folder per test (ctest runs them in parallel), removed when the test passed; a
// failed test's folder stays for a look.
struct TempDir {
  fs::path path;
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path = fs::temp_directory_path() /
           ("panonav_folder_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    if (!::testing::Test::HasFailure()) {
      std::error_code ec;
      fs::remove_all(path, ec);
    }
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
};

// A w x h image whose pixel (x, y) is (tag, x, y).
void write_frame(const fs::path& p, int w, int h, std::uint8_t tag) {
  auto img = vision::RgbImage::create(w, h);
  ASSERT_TRUE(img.is_ok());
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      std::uint8_t* px = img->mutable_view().row(y) + 3 * x;
      px[0] = tag;
      px[1] = static_cast<std::uint8_t>(x);
      px[2] = static_cast<std::uint8_t>(y);
    }
  }
  ASSERT_TRUE(codecs::write_png_rgb(p.string(), img->view()).is_ok());
}

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

ImageFolderOptions fastest(const fs::path& dir) {
  ImageFolderOptions o;
  o.folder = dir.string();
  o.replay.pacing = ReplayPacing::kFastest;
  return o;
}

TEST(ImageFolderCamera, ReplaysFramesInNameOrderWithTheirPixelsAndTimestamps) {
  const TempDir dir;
  const fs::path& d = dir.path;
  write_frame(d / "frame_0002.png", 8, 4, 2);
  write_frame(d / "frame_0000.png", 8, 4, 0);
  write_frame(d / "frame_0001.PNG", 8, 4, 1);
  write_text(d / "notes.txt", "not a frame");
  write_text(d / "ts.txt", "1000\n2000\n4000\n");
  ImageFolderOptions o = fastest(d);
  o.timestamps = (d / "ts.txt").string();
  auto cam = ImageFolderCamera::open(o);
  ASSERT_TRUE(cam.is_ok()) << cam.status().to_string();
  ASSERT_EQ((*cam)->files().size(), 3u);
  const CameraFormat f = (*cam)->format();
  EXPECT_EQ(f.format, PixelFormat::kRgb24);
  EXPECT_EQ(f.width, 8);
  EXPECT_EQ(f.height, 4);
  EXPECT_EQ(f.row_stride, 24u);
  ASSERT_TRUE((*cam)->start().is_ok());
  const std::int64_t want_ts[] = {1000, 2000, 4000};
  for (int i = 0; i < 3; ++i) {
    Frame fr;
    ASSERT_TRUE((*cam)->next(&fr, milliseconds(0)).is_ok());
    EXPECT_EQ(fr.timestamp_ns, want_ts[i]);
    EXPECT_EQ(fr.sequence, static_cast<std::uint64_t>(i));
    EXPECT_EQ(fr.bytes_used, 8u * 4u * 3u);
    for (int y = 0; y < 4; ++y) {
      for (int x = 0; x < 8; ++x) {
        const std::uint8_t* px = fr.data + y * fr.row_stride + 3 * x;
        ASSERT_EQ(px[0], i);
        ASSERT_EQ(px[1], x);
        ASSERT_EQ(px[2], y);
      }
    }
    ASSERT_TRUE((*cam)->release(&fr).is_ok());
  }
  Frame fr;
  EXPECT_TRUE(is_camera_end_of_stream((*cam)->next(&fr, milliseconds(0))));
}

TEST(ImageFolderCamera, InAScenegenFolderOnlyTheRgbImagesAreFrames) {
  const TempDir dir;
  const fs::path& d = dir.path;
  for (int i = 0; i < 2; ++i) {
    const std::string base = "00000" + std::to_string(i);
    write_frame(d / (base + "_rgb.png"), 4, 2, static_cast<std::uint8_t>(10 + i));
    write_frame(d / (base + "_depth.png"), 4, 2, 99);
    write_frame(d / (base + "_labels.png"), 4, 2, 99);
    write_text(d / (base + ".json"), "{}");
  }
  auto cam = ImageFolderCamera::open(fastest(d));
  ASSERT_TRUE(cam.is_ok()) << cam.status().to_string();
  ASSERT_EQ((*cam)->files().size(), 2u);
  ASSERT_TRUE((*cam)->start().is_ok());
  for (int i = 0; i < 2; ++i) {
    Frame fr;
    ASSERT_TRUE((*cam)->next(&fr, milliseconds(0)).is_ok());
    EXPECT_EQ(fr.data[0], 10 + i);
    ASSERT_TRUE((*cam)->release(&fr).is_ok());
  }
}

TEST(ImageFolderCamera, WithoutTimestampsFramesAreOneFrameRateApartAndLoop) {
  const TempDir dir;
  const fs::path& d = dir.path;
  write_frame(d / "a.png", 4, 2, 10);
  write_frame(d / "b.png", 4, 2, 20);
  ImageFolderOptions o = fastest(d);
  o.fps = 20.0;
  o.replay.loop = true;
  auto cam = ImageFolderCamera::open(o);
  ASSERT_TRUE(cam.is_ok());
  ASSERT_TRUE((*cam)->start().is_ok());
  for (int i = 0; i < 5; ++i) {
    Frame fr;
    ASSERT_TRUE((*cam)->next(&fr, milliseconds(0)).is_ok());
    EXPECT_EQ(fr.data[0], i % 2 == 0 ? 10 : 20);
    EXPECT_EQ(fr.timestamp_ns, i * 50000000LL) << i;
    EXPECT_EQ(fr.sequence, static_cast<std::uint64_t>(i));
    ASSERT_TRUE((*cam)->release(&fr).is_ok());
  }
}

TEST(ImageFolderCamera, AFrameOfAnotherSizeIsSkippedNamingBoth) {
  const TempDir dir;
  const fs::path& d = dir.path;
  write_frame(d / "0.png", 8, 4, 0);
  write_frame(d / "1.png", 6, 4, 1);
  write_frame(d / "2.png", 8, 4, 2);
  auto cam = ImageFolderCamera::open(fastest(d));
  ASSERT_TRUE(cam.is_ok());
  ASSERT_TRUE((*cam)->start().is_ok());
  Frame fr;
  ASSERT_TRUE((*cam)->next(&fr, milliseconds(0)).is_ok());
  ASSERT_TRUE((*cam)->release(&fr).is_ok());
  const Status s = (*cam)->next(&fr, milliseconds(0));
  EXPECT_EQ(s.code(), StatusCode::kDataLoss);
  EXPECT_EQ(s.message(), (d / "1.png").string() + ": 6x4, but the stream's frames (from " +
                             (d / "0.png").string() + ") are 8x4 (frame skipped)");
  EXPECT_EQ((*cam)->stats().errors, 1u);
  // The stream goes on with the frame after it, then ends.
  ASSERT_TRUE((*cam)->next(&fr, milliseconds(0)).is_ok());
  EXPECT_EQ(fr.data[0], 2);
  EXPECT_EQ(fr.sequence, 2u);
  ASSERT_TRUE((*cam)->release(&fr).is_ok());
  EXPECT_TRUE(is_camera_end_of_stream((*cam)->next(&fr, milliseconds(0))));
}

TEST(ImageFolderCamera, UnreadableFramesAreSkippedWhereverTheyAre) {
  const TempDir dir;
  const fs::path& d = dir.path;
  write_text(d / "0.png", "truncated");  // before the first good frame, too
  write_frame(d / "1.png", 8, 4, 1);
  write_text(d / "2.jpg", "not a JPEG");
  write_frame(d / "3.png", 8, 4, 3);
  write_text(d / "4.png", "");
  auto cam = ImageFolderCamera::open(fastest(d));
  ASSERT_TRUE(cam.is_ok()) << cam.status().to_string();
  EXPECT_EQ((*cam)->format().width, 8);
  ASSERT_TRUE((*cam)->start().is_ok());
  std::vector<int> got;
  std::vector<std::string> errors;
  Frame fr;
  for (int call = 0; call < 10; ++call) {
    const Status s = (*cam)->next(&fr, milliseconds(0));
    if (is_camera_end_of_stream(s)) break;
    if (!s.is_ok()) {
      errors.push_back(s.message());
      continue;
    }
    got.push_back(fr.data[0]);
    ASSERT_TRUE((*cam)->release(&fr).is_ok());
  }
  EXPECT_EQ(got, (std::vector<int>{1, 3}));
  ASSERT_EQ(errors.size(), 3u);
  EXPECT_NE(errors[0].find("0.png"), std::string::npos) << errors[0];
  EXPECT_NE(errors[1].find("2.jpg"), std::string::npos) << errors[1];
  EXPECT_NE(errors[2].find("4.png"), std::string::npos) << errors[2];
  EXPECT_EQ((*cam)->stats().errors, 3u);
  EXPECT_EQ((*cam)->stats().frames, 2u);
}

TEST(ImageFolderCamera, AFolderWithNoReadableFrameIsRefusedAtOpen) {
  const TempDir dir;
  const fs::path& d = dir.path;
  write_text(d / "0.png", "x");
  write_text(d / "1.jpg", "y");
  auto cam = ImageFolderCamera::open(fastest(d));
  ASSERT_FALSE(cam.is_ok());
  EXPECT_NE(cam.status().message().find("none of its 2 frames can be read; the first: "),
            std::string::npos)
      << cam.status().message();
  EXPECT_NE(cam.status().message().find("0.png"), std::string::npos);
}

TEST(ImageFolderCamera, OpenChecksTheFolderAndTheTimestamps) {
  const TempDir dir;
  const fs::path& d = dir.path;
  auto r = ImageFolderCamera::open(fastest(d));
  EXPECT_EQ(r.status().code(), StatusCode::kNotFound);
  EXPECT_EQ(r.status().message(), d.string() + ": no .png, .jpg or .jpeg files");
  r = ImageFolderCamera::open(fastest(d / "missing"));
  EXPECT_EQ(r.status().message(), (d / "missing").string() + ": no such folder");

  write_frame(d / "0.png", 4, 2, 0);
  write_frame(d / "1.png", 4, 2, 1);
  write_text(d / "ts.txt", "5\n");
  ImageFolderOptions o = fastest(d);
  o.timestamps = (d / "ts.txt").string();
  r = ImageFolderCamera::open(o);
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(r.status().message(),
            o.timestamps + " has 1 timestamps but " + d.string() + " has 2 frames");
  write_text(d / "ts.txt", "5\nx\n");
  r = ImageFolderCamera::open(o);
  EXPECT_EQ(r.status().message().rfind(o.timestamps + ":2: 'x'", 0), 0u) << r.status().message();

  write_text(d / "2.jpg", "this is not a JPEG");
  r = ImageFolderCamera::open(fastest(d));
  ASSERT_TRUE(r.is_ok());
  ASSERT_TRUE((*r)->start().is_ok());
  Frame fr;
  for (int i = 0; i < 2; ++i) {
    ASSERT_TRUE((*r)->next(&fr, milliseconds(0)).is_ok());
    ASSERT_TRUE((*r)->release(&fr).is_ok());
  }
  const Status bad = (*r)->next(&fr, milliseconds(0));
  EXPECT_FALSE(bad.is_ok());
  EXPECT_NE(bad.message().find("2.jpg"), std::string::npos) << bad.message();
  EXPECT_TRUE(is_camera_end_of_stream((*r)->next(&fr, milliseconds(0))));
}

}  // namespace
}  // namespace panonav::replay
