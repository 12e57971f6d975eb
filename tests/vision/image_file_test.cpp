// SPDX-License-Identifier: Apache-2.0
#include "codecs/image_file.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "codecs/file_bytes.hpp"
#include "codecs/npy_file.hpp"
#include "fixture_path.hpp"

namespace panonav::codecs {
namespace {

using panonav::testing::vision_fixture;

std::string temp_path(const std::string& name) {
  return ::testing::TempDir() + "imgf_" + name;
}

std::vector<std::uint8_t> bytes_of(const std::string& path) {
  Result<std::vector<std::uint8_t>> b = read_file_bytes(path);
  EXPECT_TRUE(b.is_ok()) << b.status().to_string();
  return b.is_ok() ? std::move(b).value() : std::vector<std::uint8_t>{};
}

std::vector<std::uint8_t> pixels_of(const vision::RgbImage& img) {
  return {img.data(), img.data() + img.row_stride() * static_cast<std::size_t>(img.height())};
}

// The expected RGB of a fixture, as (H, W, 3) uint8 written by make_golden.py.
NpyArray expected(const std::string& npy) {
  Result<NpyArray> a = read_npy(vision_fixture(npy));
  EXPECT_TRUE(a.is_ok()) << a.status().to_string();
  return a.is_ok() ? std::move(a).value() : NpyArray{};
}

void expect_decodes_to(const std::string& image, const std::string& npy) {
  SCOPED_TRACE(image);
  Result<vision::RgbImage> img = read_image_file(vision_fixture(image));
  ASSERT_TRUE(img.is_ok()) << img.status().to_string();
  const NpyArray want = expected(npy);
  ASSERT_EQ(want.shape.size(), 3u);
  EXPECT_EQ(static_cast<std::size_t>(img->height()), want.shape[0]);
  EXPECT_EQ(static_cast<std::size_t>(img->width()), want.shape[1]);
  EXPECT_EQ(pixels_of(*img), want.u8);
}

TEST(ImageFile, AvailableInThisBuild) {
  EXPECT_TRUE(image_io_available());
}

TEST(ImageFile, DecodesEveryPngColourTypeAndDepthToRgb8) {
  for (const char* name :
       {"rgb8", "rgba8", "gray8", "gray_alpha8", "palette8", "palette4_trns", "gray2", "gray1",
        "rgb16", "gray16", "rgba16", "rgb8_interlaced", "rgb8_pil"}) {
    expect_decodes_to(std::string("png/") + name + ".png", std::string("png/") + name + ".npy");
  }
}

TEST(ImageFile, JpegMatchesAnotherDecoder) {
  // The .npy files are PIL's decodes of the same files; PIL uses libjpeg-turbo with the same
  // default settings (islow IDCT, fancy upsampling), so the pixels agree exactly.
  for (const char* name : {"color420", "color444_odd", "progressive", "gray"}) {
    expect_decodes_to(std::string("jpeg/") + name + ".jpg", std::string("jpeg/") + name + ".npy");
  }
}

TEST(ImageFile, JpegIsCloseToTheImageThatWasEncoded) {
  Result<vision::RgbImage> img = read_image_file(vision_fixture("jpeg/color420.jpg"));
  ASSERT_TRUE(img.is_ok()) << img.status().to_string();
  const NpyArray source = expected("jpeg/source_40x24.npy");
  const std::vector<std::uint8_t> got = pixels_of(*img);
  ASSERT_EQ(got.size(), source.u8.size());
  double total = 0.0;
  for (std::size_t i = 0; i < got.size(); ++i) total += std::abs(got[i] - source.u8[i]);
  EXPECT_LT(total / static_cast<double>(got.size()), 4.0);  // quality 92
}

TEST(ImageFile, FormatComesFromTheBytesNotTheName) {
  const std::string png_named_jpg = temp_path("really_png.jpg");
  const std::string jpg_named_png = temp_path("really_jpeg.png");
  ASSERT_TRUE(write_file_bytes(png_named_jpg, bytes_of(vision_fixture("png/rgb8.png"))).is_ok());
  ASSERT_TRUE(write_file_bytes(jpg_named_png, bytes_of(vision_fixture("jpeg/gray.jpg"))).is_ok());
  Result<vision::RgbImage> a = read_image_file(png_named_jpg);
  Result<vision::RgbImage> b = read_image_file(jpg_named_png);
  ASSERT_TRUE(a.is_ok()) << a.status().to_string();
  ASSERT_TRUE(b.is_ok()) << b.status().to_string();
  EXPECT_EQ(pixels_of(*a), expected("png/rgb8.npy").u8);
  EXPECT_EQ(pixels_of(*b), expected("jpeg/gray.npy").u8);
  EXPECT_EQ(detect_image_format(bytes_of(png_named_jpg)), ImageFormat::kPng);
  EXPECT_EQ(detect_image_format(bytes_of(jpg_named_png)), ImageFormat::kJpeg);
  std::remove(png_named_jpg.c_str());
  std::remove(jpg_named_png.c_str());
}

TEST(ImageFile, RgbRoundTripThroughAStridedView) {
  const int w = 13, h = 5;
  const std::size_t stride = w * 3 + 7;
  std::vector<std::uint8_t> px(stride * h, 0x5A);
  for (int y = 0; y < h; ++y) {
    for (int i = 0; i < w * 3; ++i) px[y * stride + i] = static_cast<std::uint8_t>(y * 50 + i * 3);
  }
  const std::string path = temp_path("rt_rgb.png");
  ASSERT_TRUE(write_png_rgb(path, {px.data(), w, h, stride}).is_ok());
  const std::vector<std::uint8_t> file = bytes_of(path);
  ASSERT_GT(file.size(), 26u);
  EXPECT_EQ(file[24], 8);  // IHDR bit depth
  EXPECT_EQ(file[25], 2);  // IHDR colour type: RGB
  Result<vision::RgbImage> back = read_image_file(path);
  ASSERT_TRUE(back.is_ok()) << back.status().to_string();
  ASSERT_EQ(back->width(), w);
  ASSERT_EQ(back->height(), h);
  for (int y = 0; y < h; ++y) {
    for (int i = 0; i < w * 3; ++i) {
      ASSERT_EQ(back->data()[y * w * 3 + i], px[y * stride + i]) << y << "," << i;
    }
  }
  std::remove(path.c_str());
}

TEST(ImageFile, GrayRoundTrip) {
  const int w = 6, h = 3;
  std::vector<std::uint8_t> px(8 * h);
  for (std::size_t i = 0; i < px.size(); ++i) px[i] = static_cast<std::uint8_t>(i * 11);
  const std::string path = temp_path("rt_gray.png");
  ASSERT_TRUE(write_png_gray(path, {px.data(), w, h, 8}).is_ok());
  const std::vector<std::uint8_t> file = bytes_of(path);
  ASSERT_GT(file.size(), 26u);
  EXPECT_EQ(file[24], 8);
  EXPECT_EQ(file[25], 0);  // grey
  Result<vision::RgbImage> back = read_image_file(path);
  ASSERT_TRUE(back.is_ok()) << back.status().to_string();
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      for (int c = 0; c < 3; ++c) ASSERT_EQ(back->data()[(y * w + x) * 3 + c], px[y * 8 + x]);
    }
  }
  std::remove(path.c_str());
}

TEST(ImageFile, WriteErrorsNameTheFile) {
  std::uint8_t px[3] = {};
  const std::string nowhere = temp_path("no_such_dir/x.png");
  const Status s = write_png_rgb(nowhere, {px, 1, 1, 3});
  EXPECT_EQ(s.code(), StatusCode::kIoError);
  EXPECT_NE(s.message().find(nowhere), std::string::npos);
  EXPECT_EQ(write_png_rgb(temp_path("e.png"), {px, 0, 1, 3}).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(write_png_rgb(temp_path("e.png"), {px, 1, 1, 2}).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(write_png_gray(temp_path("e.png"), {nullptr, 1, 1, 1}).code(),
            StatusCode::kInvalidArgument);
}

TEST(ImageFile, MissingEmptyAndForeignFiles) {
  const Result<vision::RgbImage> missing = read_image_file(temp_path("absent.png"));
  EXPECT_EQ(missing.status().code(), StatusCode::kNotFound);
  EXPECT_NE(missing.status().message().find("absent.png"), std::string::npos);

  const std::string empty = temp_path("empty.png");
  ASSERT_TRUE(write_file_bytes(empty, {}).is_ok());
  const Result<vision::RgbImage> e = read_image_file(empty);
  EXPECT_EQ(e.status().code(), StatusCode::kDataLoss);
  EXPECT_NE(e.status().message().find("empty.png: empty file"), std::string::npos);

  const std::uint8_t gif[] = {'G', 'I', 'F', '8', '9', 'a', 1, 0, 1, 0};
  const Result<vision::RgbImage> g = decode_image(gif, "anim.gif");
  EXPECT_EQ(g.status().code(), StatusCode::kUnsupported);
  EXPECT_NE(g.status().message().find("anim.gif: not a PNG or JPEG file (starts with 47 49 46"),
            std::string::npos)
      << g.status().message();
  std::remove(empty.c_str());
}

TEST(ImageFile, EveryTruncationIsAnError) {
  for (const char* name : {"png/rgb8_interlaced.png", "png/palette4_trns.png", "png/rgb16.png",
                           "jpeg/color420.jpg", "jpeg/progressive.jpg"}) {
    const std::vector<std::uint8_t> full = bytes_of(vision_fixture(name));
    ASSERT_FALSE(full.empty());
    ASSERT_TRUE(decode_image(full, name).is_ok()) << name;
    for (std::size_t n = 0; n < full.size(); ++n) {
      const Result<vision::RgbImage> r = decode_image(std::span(full.data(), n), "cut");
      ASSERT_EQ(r.status().code(), StatusCode::kDataLoss) << name << " cut to " << n;
      ASSERT_EQ(r.status().message().rfind("cut: ", 0), 0u) << r.status().message();
    }
  }
  const std::vector<std::uint8_t> png = bytes_of(vision_fixture("png/rgb8.png"));
  const Result<vision::RgbImage> r =
      decode_image(std::span(png.data(), png.size() / 2), "half.png");
  EXPECT_NE(r.status().message().find("truncated PNG"), std::string::npos) << r.status().message();
  const std::vector<std::uint8_t> jpg = bytes_of(vision_fixture("jpeg/color420.jpg"));
  const Result<vision::RgbImage> j =
      decode_image(std::span(jpg.data(), jpg.size() / 2), "half.jpg");
  EXPECT_NE(j.status().message().find("truncated JPEG"), std::string::npos) << j.status().message();
}

TEST(ImageFile, CorruptHeadersAndDataAreErrors) {
  std::vector<std::uint8_t> png = bytes_of(vision_fixture("png/rgb8.png"));
  png[png.size() / 2] ^= 0x40;  // inside IDAT: its CRC no longer matches
  const Result<vision::RgbImage> p = decode_image(png, "crc.png");
  EXPECT_EQ(p.status().code(), StatusCode::kDataLoss);
  EXPECT_NE(p.status().message().find("crc.png: corrupt PNG"), std::string::npos)
      << p.status().message();

  png = bytes_of(vision_fixture("png/rgb8.png"));
  png[16] = 0x7F;  // IHDR width 2^31-ish (and a bad CRC)
  EXPECT_EQ(decode_image(png, "w.png").status().code(), StatusCode::kDataLoss);

  std::vector<std::uint8_t> jpg = bytes_of(vision_fixture("jpeg/color420.jpg"));
  // The first SOF0 marker (FF C0): zero its component count.
  std::size_t sof = 2;
  while (sof + 1 < jpg.size() && !(jpg[sof] == 0xFF && jpg[sof + 1] == 0xC0)) ++sof;
  ASSERT_LT(sof + 9, jpg.size());
  jpg[sof + 9] = 0;
  const Result<vision::RgbImage> j = decode_image(jpg, "sof.jpg");
  EXPECT_EQ(j.status().code(), StatusCode::kDataLoss);
  EXPECT_NE(j.status().message().find("sof.jpg: corrupt JPEG"), std::string::npos)
      << j.status().message();
}

TEST(ImageFile, RandomCorruptionNeverCrashes) {
  unsigned seed = 12345;
  auto next = [&seed] {
    seed = seed * 1664525u + 1013904223u;
    return seed >> 8;
  };
  for (const char* name : {"png/rgb8_pil.png", "png/palette8.png", "jpeg/color420.jpg",
                           "jpeg/progressive.jpg", "jpeg/gray.jpg"}) {
    const std::vector<std::uint8_t> full = bytes_of(vision_fixture(name));
    for (int trial = 0; trial < 300; ++trial) {
      std::vector<std::uint8_t> bad = full;
      const int flips = 1 + static_cast<int>(next() % 4);
      for (int f = 0; f < flips; ++f) bad[next() % bad.size()] = static_cast<std::uint8_t>(next());
      const Result<vision::RgbImage> r = decode_image(bad, name);
      if (r.is_ok()) {
        EXPECT_GT(r->width(), 0);
      } else {
        EXPECT_FALSE(r.status().message().empty());
      }
    }
  }
}

// The real panoramas of shared/data/real360 (not in the repository; see its SOURCES.md). Where
// the folder is absent the test is skipped.
TEST(RealPanoramas, DecodeToTheirListedSizes) {
  const char* env = std::getenv("PANONAV_REAL360_DIR");
  const std::filesystem::path dir = env != nullptr ? std::filesystem::path(env)
                                                   : std::filesystem::path(PANONAV_SOURCE_DIR) /
                                                         ".." / "shared" / "data" / "real360";
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) GTEST_SKIP() << dir << " is absent";
  const struct {
    const char* file;
    int width, height;
  } listed[] = {{"captured_hall.png", 1024, 512},
                {"captured_room.png", 1024, 512},
                {"sun360_hotel_bedroom.png", 1024, 512},
                {"sun360_hotel_room.jpg", 1036, 518},
                {"sun360_living_dining.jpg", 1036, 518},
                {"sun360_living_room.jpg", 1036, 518},
                {"matterport_bedroom_suite.jpg", 2048, 1024}};
  int found = 0;
  for (const auto& p : listed) {
    const std::filesystem::path path = dir / p.file;
    if (!std::filesystem::exists(path, ec)) continue;
    ++found;
    const Result<vision::RgbImage> img = read_image_file(path.string());
    ASSERT_TRUE(img.is_ok()) << img.status().to_string();
    EXPECT_EQ(img->width(), p.width) << p.file;
    EXPECT_EQ(img->height(), p.height) << p.file;
    // A real photograph is neither blank nor a single colour.
    const std::uint8_t* px = img->data();
    const std::size_t n = img->row_stride() * static_cast<std::size_t>(img->height());
    std::size_t differing = 0;
    for (std::size_t i = 3; i < n; i += 3) differing += px[i] != px[0];
    EXPECT_GT(differing, n / 3 / 2) << p.file;
  }
  if (found == 0) GTEST_SKIP() << "no listed panorama in " << dir;
}

}  // namespace
}  // namespace panonav::codecs
