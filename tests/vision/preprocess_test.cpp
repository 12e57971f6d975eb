// SPDX-License-Identifier: Apache-2.0
// Preprocessor behaviour that needs no golden file: option checks, zero allocations per frame,
// malformed frames that fail alone, and the streaming resize against ResizePlan (itself checked
// against PyTorch in resize_golden_test.cpp).
#include "vision/preprocessor.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "common/alloc_counter.hpp"
#include "fixture_path.hpp"
#include "vision/resize.hpp"

namespace panonav::vision {
namespace {

using panonav::testing::vision_fixture;

std::vector<std::uint8_t> noise(std::size_t n, unsigned seed) {
  std::vector<std::uint8_t> v(n);
  for (auto& b : v) {
    seed = seed * 1103515245u + 12345u;
    b = static_cast<std::uint8_t>(seed >> 23);
  }
  return v;
}

std::vector<std::uint8_t> read_fixture(const std::string& name) {
  std::ifstream f(vision_fixture("preprocess/" + name), std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

PreprocessOptions raw(PixelFormat f, int w, int h, int tw, int th) {
  PreprocessOptions o;
  o.format = f;
  o.width = w;
  o.height = h;
  o.target_width = tw;
  o.target_height = th;
  return o;
}

struct Output {
  Output(int width, int height)
      : floats(static_cast<std::size_t>(width) * height * 3), w(width), h(height) {}
  MutableFloatImageView view() { return {floats.data(), w, h, static_cast<std::size_t>(w) * 3}; }
  std::vector<float> floats;
  int w, h;
};

// Without libjpeg an MJPEG preprocessor cannot be made, and says why.
TEST(Preprocessor, MjpegWithoutLibjpegSaysSo) {
  if (MjpegDecoder::available()) GTEST_SKIP() << "this build has libjpeg";
  Result<Preprocessor> p = Preprocessor::create(raw(PixelFormat::kMjpeg, 64, 32, 16, 8));
  ASSERT_FALSE(p.is_ok());
  EXPECT_EQ(p.status().code(), StatusCode::kUnsupported);
  EXPECT_NE(p.status().message().find("PANONAV_WITH_IMAGE_IO"), std::string::npos);
}

TEST(Preprocessor, RejectsBadOptionsWithTheReason) {
  auto expect_error = [](const PreprocessOptions& o, const char* words) {
    Result<Preprocessor> p = Preprocessor::create(o);
    ASSERT_FALSE(p.is_ok());
    EXPECT_EQ(p.status().code(), StatusCode::kInvalidArgument);
    EXPECT_NE(p.status().message().find(words), std::string::npos) << p.status().message();
  };
  expect_error(raw(PixelFormat::kYuyv, 0, 10, 8, 4), "frame size");
  expect_error(raw(PixelFormat::kYuyv, 31, 10, 8, 4), "even");
  expect_error(raw(PixelFormat::kNv12, 31, 10, 8, 4), "even");
  expect_error(raw(PixelFormat::kRgb24, 32, 10, 0, 4), "target size");
  PreprocessOptions o = raw(PixelFormat::kRgb24, 32, 10, 8, 4);
  o.row_stride = 95;  // below 32 * 3
  expect_error(o, "row stride 95");
  o = raw(PixelFormat::kYuyv, 32, 10, 8, 4);
  o.row_stride = 63;
  expect_error(o, "row stride 63");
  o = raw(static_cast<PixelFormat>(99), 32, 10, 8, 4);
  expect_error(o, "unknown pixel format");
}

TEST(Preprocessor, NoAllocationPerFrameInAnyFormat) {
  if (!panonav::testing::counts_malloc()) GTEST_SKIP() << "malloc is not counted under ASan";
  const std::vector<std::uint8_t> jpeg = read_fixture("jpeg420.jpg");
  ASSERT_FALSE(jpeg.empty());
  struct Setup {
    PreprocessOptions options;
    std::vector<std::uint8_t> frame;
  };
  std::vector<Setup> setups;
  for (PreprocessFilter f : {PreprocessFilter::kAuto, PreprocessFilter::kBicubic}) {
    PreprocessOptions o = raw(PixelFormat::kYuyv, 640, 320, 512, 256);
    o.filter = f;
    setups.push_back({o, noise(640 * 320 * 2, 1)});
    o = raw(PixelFormat::kNv12, 640, 320, 512, 256);
    o.filter = f;
    setups.push_back({o, noise(640 * 480, 2)});
    o = raw(PixelFormat::kRgb24, 640, 320, 700, 256);  // grows along x, shrinks along y
    o.filter = f;
    o.row_stride = 2000;
    setups.push_back({o, noise(2000 * 320, 3)});
    o = raw(PixelFormat::kMjpeg, 70, 38, 32, 16);
    o.filter = f;
    if (MjpegDecoder::available()) setups.push_back({o, jpeg});
  }
  // Dual fisheye: the remap table and the whole-frame conversion it reads from.
  const FisheyeCalibration rig{400, 200, {{99.5, 99.5, 95, 190}, {299.5, 99.5, 95, 190}}};
  for (PixelFormat f : {PixelFormat::kRgb24, PixelFormat::kYuyv, PixelFormat::kNv12}) {
    PreprocessOptions o = raw(f, 400, 200, 64, 32);
    o.fisheye = rig;
    setups.push_back({o, noise(400 * 200 * 3, 4)});
  }
  for (Setup& s : setups) {
    SCOPED_TRACE(pixel_format_name(s.options.format));
    Result<Preprocessor> p = Preprocessor::create(s.options);
    ASSERT_TRUE(p.is_ok()) << p.status().to_string();
    Output out(s.options.target_width, s.options.target_height);
    // From the very first frame: nothing may be allocated lazily.
    const std::uint64_t before = panonav::testing::allocation_count();
    for (int i = 0; i < 3; ++i) {
      const Status st = p->process(s.frame.data(), s.frame.size(), out.view());
      ASSERT_TRUE(st.is_ok()) << st.to_string();
    }
    EXPECT_EQ(panonav::testing::allocation_count() - before, 0u);
  }
}

TEST(Preprocessor, ShortFramesFailAloneAndNameTheSizes) {
  PreprocessOptions o = raw(PixelFormat::kYuyv, 64, 32, 16, 8);
  o.row_stride = 160;
  Result<Preprocessor> p = Preprocessor::create(o);
  ASSERT_TRUE(p.is_ok());
  EXPECT_EQ(p->min_frame_bytes(), 160u * 31 + 128);
  Output out(16, 8);
  const std::vector<std::uint8_t> good = noise(160 * 32, 5);
  // A frame written with the tight stride (128) instead of the configured one is too short.
  Status s = p->process(good.data(), 128 * 32, out.view());
  EXPECT_EQ(s.code(), StatusCode::kDataLoss);
  EXPECT_NE(s.message().find("needs 5088"), std::string::npos) << s.message();
  EXPECT_EQ(p->process(nullptr, 0, out.view()).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(p->process(good.data(), good.size(), {out.floats.data(), 15, 8, 45}).code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(p->process(good.data(), good.size(), {out.floats.data(), 16, 8, 47}).code(),
            StatusCode::kInvalidArgument);
  ASSERT_TRUE(p->process(good.data(), good.size(), out.view()).is_ok());
  const std::vector<float> first = out.floats;
  ASSERT_TRUE(p->process(good.data(), p->min_frame_bytes(), out.view()).is_ok());
  EXPECT_EQ(out.floats, first);

  // NV12: the chroma plane follows height rows of the luma stride.
  Result<Preprocessor> q = Preprocessor::create(raw(PixelFormat::kNv12, 64, 33, 16, 8));
  ASSERT_TRUE(q.is_ok());
  EXPECT_EQ(q->min_frame_bytes(), 64u * 33 + 64u * 17);
  const std::vector<std::uint8_t> nv12 = noise(64 * 50, 6);
  EXPECT_EQ(q->process(nv12.data(), 64 * 50 - 1, out.view()).code(), StatusCode::kDataLoss);
  EXPECT_TRUE(q->process(nv12.data(), 64 * 50, out.view()).is_ok());
}

TEST(Preprocessor, BadJpegFramesFailAloneAndTheNextGoodOneDecodes) {
  if (!MjpegDecoder::available()) GTEST_SKIP() << "built without libjpeg (PANONAV_WITH_IMAGE_IO)";
  const std::vector<std::uint8_t> jpeg = read_fixture("jpeg420.jpg");
  ASSERT_GT(jpeg.size(), 200u);
  Result<Preprocessor> p = Preprocessor::create(raw(PixelFormat::kMjpeg, 70, 38, 32, 16));
  ASSERT_TRUE(p.is_ok()) << p.status().to_string();
  Output out(32, 16);
  ASSERT_TRUE(p->process(jpeg.data(), jpeg.size(), out.view()).is_ok());
  const std::vector<float> want = out.floats;

  auto expect = [&](const std::vector<std::uint8_t>& frame, StatusCode code, const char* words) {
    const Status s = p->process(frame.data(), frame.size(), out.view());
    EXPECT_EQ(s.code(), code) << s.to_string();
    EXPECT_NE(s.message().find(words), std::string::npos) << s.message();
    // The next good frame decodes to the same image as before.
    std::fill(out.floats.begin(), out.floats.end(), -1.0f);
    const Status again = p->process(jpeg.data(), jpeg.size(), out.view());
    ASSERT_TRUE(again.is_ok()) << again.to_string();
    EXPECT_EQ(out.floats, want);
  };
  // Cut inside the entropy-coded data, and just before EOI.
  expect(std::vector<std::uint8_t>(jpeg.begin(), jpeg.begin() + jpeg.size() / 2),
         StatusCode::kDataLoss, "truncated");
  expect(std::vector<std::uint8_t>(jpeg.begin(), jpeg.end() - 2), StatusCode::kDataLoss,
         "truncated");
  // Not a JPEG at all, and too short to be one.
  expect(noise(500, 9), StatusCode::kDataLoss, "corrupt");
  expect({0xFF, 0xD8}, StatusCode::kDataLoss, "too short");
  // Damaged entropy-coded data: libjpeg would only warn and paint grey.
  std::vector<std::uint8_t> damaged = jpeg;
  for (std::size_t i = damaged.size() - 200; i < damaged.size() - 150; ++i) damaged[i] = 0xFF;
  {
    const Status s = p->process(damaged.data(), damaged.size(), out.view());
    EXPECT_FALSE(s.is_ok());
    EXPECT_EQ(s.code(), StatusCode::kDataLoss) << s.to_string();
  }
  expect(jpeg, StatusCode::kOk, "");  // and it still works after that
  // A JPEG of another size.
  Result<Preprocessor> other = Preprocessor::create(raw(PixelFormat::kMjpeg, 64, 38, 32, 16));
  ASSERT_TRUE(other.is_ok());
  const Status s = other->process(jpeg.data(), jpeg.size(), out.view());
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("70x38, expected 64x38"), std::string::npos) << s.message();
}

// UVC cameras send MJPEG without Huffman tables (no DHT segment), relying on the standard
// tables of JPEG Annex K.3; PIL encodes with those same tables, so dropping its DHT segments
// must decode to the very same image.
TEST(Preprocessor, MjpegWithoutHuffmanTablesUsesTheStandardOnes) {
  if (!MjpegDecoder::available()) GTEST_SKIP() << "built without libjpeg (PANONAV_WITH_IMAGE_IO)";
  const std::vector<std::uint8_t> jpeg = read_fixture("jpeg422.jpg");
  ASSERT_GT(jpeg.size(), 4u);
  std::vector<std::uint8_t> stripped(jpeg.begin(), jpeg.begin() + 2);  // SOI
  std::size_t at = 2;
  int dropped = 0;
  // Marker segments up to the start of scan: FF xx, then a big-endian length that counts itself.
  while (at + 4 <= jpeg.size() && jpeg[at] == 0xFF && jpeg[at + 1] != 0xDA) {
    const std::size_t len = (static_cast<std::size_t>(jpeg[at + 2]) << 8) | jpeg[at + 3];
    ASSERT_LE(at + 2 + len, jpeg.size());
    if (jpeg[at + 1] == 0xC4) {
      ++dropped;
    } else {
      stripped.insert(stripped.end(), jpeg.begin() + static_cast<std::ptrdiff_t>(at),
                      jpeg.begin() + static_cast<std::ptrdiff_t>(at + 2 + len));
    }
    at += 2 + len;
  }
  ASSERT_GT(dropped, 0);
  stripped.insert(stripped.end(), jpeg.begin() + static_cast<std::ptrdiff_t>(at), jpeg.end());
  Result<Preprocessor> p = Preprocessor::create(raw(PixelFormat::kMjpeg, 70, 38, 70, 38));
  ASSERT_TRUE(p.is_ok());
  Output want(70, 38), got(70, 38);
  ASSERT_TRUE(p->process(jpeg.data(), jpeg.size(), want.view()).is_ok());
  const std::uint64_t before = panonav::testing::allocation_count();
  for (int i = 0; i < 2; ++i) {
    const Status s = p->process(stripped.data(), stripped.size(), got.view());
    ASSERT_TRUE(s.is_ok()) << s.to_string();
  }
  EXPECT_EQ(panonav::testing::allocation_count(), before);
  EXPECT_EQ(got.floats, want.floats);
}

// A camera-sized progressive JPEG keeps all its coefficients (about 6 bytes per pixel), more
// than the baseline arena holds: it fails alone unless allow_progressive_jpeg sized the arena.
TEST(Preprocessor, ProgressiveJpegNeedsItsOption) {
  if (!MjpegDecoder::available()) GTEST_SKIP() << "built without libjpeg (PANONAV_WITH_IMAGE_IO)";
  const std::vector<std::uint8_t> progressive = read_fixture("jpeg_progressive_1920x960.jpg");
  const std::vector<std::uint8_t> baseline = read_fixture("jpeg_baseline_1920x960.jpg");
  ASSERT_FALSE(progressive.empty());
  ASSERT_FALSE(baseline.empty());
  Output out(512, 256);
  PreprocessOptions o = raw(PixelFormat::kMjpeg, 1920, 960, 512, 256);
  Result<Preprocessor> p = Preprocessor::create(o);
  ASSERT_TRUE(p.is_ok());
  const Status s = p->process(progressive.data(), progressive.size(), out.view());
  EXPECT_EQ(s.code(), StatusCode::kResourceExhausted) << s.to_string();
  EXPECT_NE(s.message().find("allow_progressive"), std::string::npos);
  ASSERT_TRUE(p->process(baseline.data(), baseline.size(), out.view()).is_ok());
  const std::vector<float> want = out.floats;

  o.allow_progressive_jpeg = true;
  Result<Preprocessor> q = Preprocessor::create(o);
  ASSERT_TRUE(q.is_ok());
  EXPECT_GE(MjpegDecoder::arena_bytes({1920, 960, true}),
            MjpegDecoder::arena_bytes({1920, 960, false}) + 6u * 1920 * 960);
  const std::uint64_t before = panonav::testing::allocation_count();
  ASSERT_TRUE(q->process(progressive.data(), progressive.size(), out.view()).is_ok());
  EXPECT_EQ(panonav::testing::allocation_count(), before);
  // Same picture, same quality setting: the two encodings decode to nearly the same pixels.
  double diff = 0.0;
  for (std::size_t i = 0; i < want.size(); ++i) diff += std::abs(out.floats[i] - want[i]);
  EXPECT_LT(diff / static_cast<double>(want.size()), 2.0 / 255.0);
}

// Decoding at reduced size with libjpeg's scaled IDCT gives nearly the full decode's result on
// camera-sized smooth content (1920 -> 960 -> 512 against 1920 -> 512); on the small noisy
// fixtures (70 -> 35 -> 32 against 70 -> 32) the two filter footprints differ a lot relative to
// the noise, so there the bound only says the picture is the same one.
TEST(Preprocessor, JpegDctDownscaleIsCloseToTheFullDecode) {
  if (!MjpegDecoder::available()) GTEST_SKIP() << "built without libjpeg (PANONAV_WITH_IMAGE_IO)";
  for (const char* name : {"jpeg420.jpg", "jpeg422.jpg", "jpeg_baseline_1920x960.jpg"}) {
    SCOPED_TRACE(name);
    const std::vector<std::uint8_t> jpeg = read_fixture(name);
    ASSERT_FALSE(jpeg.empty());
    const bool big = std::string(name).find("1920") != std::string::npos;
    PreprocessOptions o = big ? raw(PixelFormat::kMjpeg, 1920, 960, 512, 256)
                              : raw(PixelFormat::kMjpeg, 70, 38, 32, 16);
    Output full(o.target_width, o.target_height), fast(o.target_width, o.target_height);
    Result<Preprocessor> p = Preprocessor::create(o);
    ASSERT_TRUE(p.is_ok());
    ASSERT_TRUE(p->process(jpeg.data(), jpeg.size(), full.view()).is_ok());
    o.mjpeg_dct_downscale = true;
    Result<Preprocessor> q = Preprocessor::create(o);
    ASSERT_TRUE(q.is_ok());
    const std::uint64_t before = panonav::testing::allocation_count();
    ASSERT_TRUE(q->process(jpeg.data(), jpeg.size(), fast.view()).is_ok());
    EXPECT_EQ(panonav::testing::allocation_count(), before);
    double sum = 0.0, worst = 0.0;
    for (std::size_t i = 0; i < full.floats.size(); ++i) {
      const double d = std::abs(full.floats[i] - fast.floats[i]);
      sum += d;
      worst = std::max(worst, d);
    }
    const double mean = sum / static_cast<double>(full.floats.size());
    EXPECT_LT(mean, (big ? 0.5 : 15.0) / 255.0);
    EXPECT_LT(worst, (big ? 3.0 : 120.0) / 255.0);
    EXPECT_GT(worst, 0.0);  // it really took the other path
    std::printf("%s: dct downscale vs full decode: mean %.2f, max %.2f levels\n", name,
                mean * 255.0, worst * 255.0);
  }
  PreprocessOptions o = raw(PixelFormat::kMjpeg, 400, 200, 64, 32);
  o.mjpeg_dct_downscale = true;
  o.fisheye = FisheyeCalibration{400, 200, {{99.5, 99.5, 90, 180}, {299.5, 99.5, 90, 180}}};
  EXPECT_FALSE(Preprocessor::create(o).is_ok());
}

// For an RGB24 frame the streaming resize computes exactly what ResizePlan does: the same taps,
// the same order of float operations.
TEST(Preprocessor, StreamingResizeEqualsResizePlanBitForBit) {
  const int sizes[][4] = {{41, 23, 16, 8}, {41, 23, 80, 45}, {1920, 960, 512, 256},
                          {37, 5, 3, 11},  {13, 7, 13, 7},   {300, 20, 7, 19}};
  const std::pair<PreprocessFilter, ResizeFilter> filters[] = {
      {PreprocessFilter::kArea, ResizeFilter::kArea},
      {PreprocessFilter::kBilinear, ResizeFilter::kBilinear},
      {PreprocessFilter::kBicubic, ResizeFilter::kBicubic}};
  for (const auto& sz : sizes) {
    const std::size_t stride = static_cast<std::size_t>(sz[0]) * 3 + 5;
    const std::vector<std::uint8_t> frame = noise(stride * sz[1], 11);
    for (const auto& [pf, rf] : filters) {
      SCOPED_TRACE(std::to_string(sz[0]) + "x" + std::to_string(sz[1]) + " -> " +
                   std::to_string(sz[2]) + "x" + std::to_string(sz[3]) + " " +
                   resize_filter_name(rf));
      PreprocessOptions o = raw(PixelFormat::kRgb24, sz[0], sz[1], sz[2], sz[3]);
      o.row_stride = stride;
      o.filter = pf;
      Result<Preprocessor> p = Preprocessor::create(o);
      ASSERT_TRUE(p.is_ok());
      Output got(sz[2], sz[3]), want(sz[2], sz[3]);
      ASSERT_TRUE(p->process(frame.data(), frame.size(), got.view()).is_ok());
      Result<ResizePlan> plan = ResizePlan::create({sz[0], sz[1], sz[2], sz[3], rf});
      ASSERT_TRUE(plan.is_ok());
      ASSERT_TRUE(plan->run({frame.data(), sz[0], sz[1], stride}, want.view()).is_ok());
      EXPECT_EQ(got.floats, want.floats);
    }
  }
}

// Known colours: limited-range black, white and the primaries' nominal codes.
TEST(YuvToRgb, NominalCodesGiveNominalColours) {
  struct Code {
    std::uint8_t y, u, v, r, g, b;
  };
  // BT.601 limited range: 75 % bars would blur the check; these are the 100 % points.
  const Code limited[] = {{16, 128, 128, 0, 0, 0},   {235, 128, 128, 255, 255, 255},
                          {81, 90, 240, 255, 0, 0},  {145, 54, 34, 0, 255, 0},
                          {41, 240, 110, 0, 0, 255}, {126, 128, 128, 128, 128, 128}};
  for (const Code& c : limited) {
    const std::uint8_t yuyv[4] = {c.y, c.u, c.y, c.v};
    std::uint8_t rgb[6];
    yuyv_row_to_rgb(yuyv, 2, yuv_coefficients(YuvRange::kLimited), rgb);
    for (int i = 0; i < 6; i += 3) {
      EXPECT_NEAR(rgb[i + 0], c.r, 1) << int(c.y) << " " << int(c.u) << " " << int(c.v);
      EXPECT_NEAR(rgb[i + 1], c.g, 1);
      EXPECT_NEAR(rgb[i + 2], c.b, 1);
    }
  }
  const std::uint8_t full[4] = {0, 128, 255, 128};
  std::uint8_t rgb[6];
  yuyv_row_to_rgb(full, 2, yuv_coefficients(YuvRange::kFull), rgb);
  EXPECT_EQ(rgb[0], 0);
  EXPECT_EQ(rgb[3], 255);
  EXPECT_EQ(rgb[4], 255);
  EXPECT_EQ(rgb[5], 255);
}

}  // namespace
}  // namespace panonav::vision
