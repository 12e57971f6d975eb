// SPDX-License-Identifier: Apache-2.0
// Preprocessor against tools/make_vision_fixture.py: each conversion (YUYV, NV12, RGB24 with
// padded rows, MJPEG) and each resize, listed in fixtures/vision/preprocess/cases.txt, whose
// reference is numpy written from the definitions (and PIL for decoding the JPEGs).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "common/npy.hpp"
#include "fixture_path.hpp"
#include "vision/preprocessor.hpp"
#include "vision/yuv_to_rgb.hpp"

namespace panonav::vision {
namespace {

using panonav::testing::vision_fixture;

struct Case {
  std::string kind, label, format, range, frame, filter, golden;
  int width = 0, height = 0, out_width = 0, out_height = 0;
  std::size_t stride = 0;
};

std::string path_of(const std::string& name) {
  return vision_fixture("preprocess/" + name);
}

std::vector<Case> load_cases() {
  std::vector<Case> cases;
  std::ifstream in(path_of("cases.txt"));
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream f(line);
    Case c;
    f >> c.kind >> c.label >> c.format >> c.width >> c.height >> c.stride >> c.range >> c.frame;
    if (c.kind == "resize") {
      f >> c.filter >> c.out_width >> c.out_height >> c.golden;
    } else {
      f >> c.golden;
      c.filter = "auto";
      c.out_width = c.width;  // same size: the resize is the identity
      c.out_height = c.height;
    }
    if (f) cases.push_back(c);
  }
  return cases;
}

std::vector<std::uint8_t> frame_bytes(const Case& c) {
  if (c.frame.ends_with(".npy")) {
    auto a = panonav::testing::read_npy<std::uint8_t>(path_of(c.frame));
    EXPECT_TRUE(a.is_ok()) << a.status().to_string();
    return a.is_ok() ? a->data : std::vector<std::uint8_t>{};
  }
  std::ifstream f(path_of(c.frame), std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

PreprocessOptions options_for(const Case& c) {
  PreprocessOptions o;
  PixelFormat format = PixelFormat::kRgb24;
  EXPECT_TRUE(parse_pixel_format(c.format.c_str(), &format)) << c.format;
  o.format = format;
  o.width = c.width;
  o.height = c.height;
  o.row_stride = c.stride;
  o.yuv_range = c.range == "full" ? YuvRange::kFull : YuvRange::kLimited;
  o.target_width = c.out_width;
  o.target_height = c.out_height;
  o.filter = c.filter == "area"       ? PreprocessFilter::kArea
             : c.filter == "bilinear" ? PreprocessFilter::kBilinear
             : c.filter == "bicubic"  ? PreprocessFilter::kBicubic
                                      : PreprocessFilter::kAuto;
  o.allow_progressive_jpeg = c.label == "jpeg_progressive";
  return o;
}

TEST(PreprocessGolden, EveryCaseMatchesTheNumpyReference) {
  const std::vector<Case> cases = load_cases();
  ASSERT_GE(cases.size(), 20u) << "preprocess/cases.txt is missing or short";
  int converts = 0, resizes = 0;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.kind + " " + c.golden);
    if (c.format == "mjpeg" && !MjpegDecoder::available()) {
      std::printf("skipping %s: built without libjpeg\n", c.golden.c_str());
      continue;
    }
    const std::vector<std::uint8_t> frame = frame_bytes(c);
    ASSERT_FALSE(frame.empty());
    Result<Preprocessor> p = Preprocessor::create(options_for(c));
    ASSERT_TRUE(p.is_ok()) << p.status().to_string();
    const std::size_t n = static_cast<std::size_t>(c.out_width) * c.out_height * 3;
    std::vector<float> got(n, std::nanf(""));
    const Status s = p->process(
        frame.data(), frame.size(),
        {got.data(), c.out_width, c.out_height, static_cast<std::size_t>(c.out_width) * 3});
    ASSERT_TRUE(s.is_ok()) << s.to_string();
    float worst = 0.0f;
    if (c.kind == "convert") {
      auto want = panonav::testing::read_npy<std::uint8_t>(path_of(c.golden));
      ASSERT_TRUE(want.is_ok()) << want.status().to_string();
      ASSERT_EQ(want->size(), n);
      // Same size: the output is the converted image / 255, so every level must match.
      for (std::size_t i = 0; i < n; ++i) {
        worst = std::max(worst, std::abs(got[i] * 255.0f - static_cast<float>(want->data[i])));
      }
      EXPECT_LE(worst, 1e-3f);
      ++converts;
    } else {
      auto want = panonav::testing::read_npy<float>(path_of(c.golden));
      ASSERT_TRUE(want.is_ok()) << want.status().to_string();
      ASSERT_EQ(want->size(), n);
      for (std::size_t i = 0; i < n; ++i) worst = std::max(worst, std::abs(got[i] - want->data[i]));
      EXPECT_LE(worst, 2e-6f);
      ++resizes;
    }
  }
  EXPECT_GE(converts, MjpegDecoder::available() ? 9 : 5);
  EXPECT_GE(resizes, MjpegDecoder::available() ? 12 : 11);
}

// The row converters alone, byte for byte, on the YUYV and NV12 fixtures.
TEST(PreprocessGolden, RowConvertersAreExact) {
  for (const char* range : {"limited", "full"}) {
    SCOPED_TRACE(range);
    const YuvCoefficients k =
        yuv_coefficients(std::string(range) == "full" ? YuvRange::kFull : YuvRange::kLimited);
    auto yuyv = panonav::testing::read_npy<std::uint8_t>(path_of("yuyv_38x22_s80.npy"));
    auto want = panonav::testing::read_npy<std::uint8_t>(
        path_of(std::string("yuyv_") + range + "_rgb.npy"));
    ASSERT_TRUE(yuyv.is_ok() && want.is_ok());
    std::vector<std::uint8_t> row(38 * 3);
    for (int y = 0; y < 22; ++y) {
      yuyv_row_to_rgb(yuyv->data.data() + y * 80, 38, k, row.data());
      ASSERT_EQ(0, std::memcmp(row.data(), want->data.data() + y * 38 * 3, row.size())) << y;
    }
    auto nv12 = panonav::testing::read_npy<std::uint8_t>(path_of("nv12_38x21_s40.npy"));
    auto want12 = panonav::testing::read_npy<std::uint8_t>(
        path_of(std::string("nv12_") + range + "_rgb.npy"));
    ASSERT_TRUE(nv12.is_ok() && want12.is_ok());
    for (int y = 0; y < 21; ++y) {
      nv12_row_to_rgb(nv12->data.data() + y * 40, nv12->data.data() + (21 + y / 2) * 40, 38, k,
                      row.data());
      ASSERT_EQ(0, std::memcmp(row.data(), want12->data.data() + y * 38 * 3, row.size())) << y;
    }
  }
}

}  // namespace
}  // namespace panonav::vision
