// SPDX-License-Identifier: Apache-2.0
// Damaged JPEG data must fail, in the file decoder and in the camera's MJPEG decoder alike:
// libjpeg only warns about it and paints what it could not decode grey. Each damage below is
// one that libjpeg notices (JPEG has no checksum, so damage that happens to resynchronise the
// entropy decoder cannot be noticed at all), and each was decoded with status OK before.
#include <gtest/gtest.h>

#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "codecs/file_bytes.hpp"
#include "codecs/image_file.hpp"
#include "crafted_images.hpp"
#include "fixture_path.hpp"
#include "vision/mjpeg_decoder.hpp"

namespace panonav {
namespace {

using testing::Bytes;
using testing::vision_fixture;

// The middle of the entropy-coded data of the first scan (EOI excluded).
std::size_t scan_middle(const Bytes& jpg) {
  const std::size_t start = testing::jpeg_scan_data_start(jpg);
  EXPECT_GT(start, 0u);
  return (start + jpg.size() - 2) / 2;
}

Bytes flip_run(Bytes jpg) {  // 32 bytes XORed with 0x55
  const std::size_t mid = scan_middle(jpg);
  for (std::size_t i = mid; i < mid + 32; ++i) jpg[i] ^= 0x55;
  return jpg;
}

Bytes zero_run(Bytes jpg) {  // 32 bytes set to zero
  const std::size_t mid = scan_middle(jpg);
  for (std::size_t i = mid; i < mid + 32; ++i) jpg[i] = 0;
  return jpg;
}

Bytes repeat_run(Bytes jpg) {  // 16 bytes received twice
  const std::size_t mid = scan_middle(jpg);
  const Bytes run(jpg.begin() + static_cast<std::ptrdiff_t>(mid),
                  jpg.begin() + static_cast<std::ptrdiff_t>(mid + 16));
  jpg.insert(jpg.begin() + static_cast<std::ptrdiff_t>(mid), run.begin(), run.end());
  return jpg;
}

Bytes all_ones(Bytes jpg) {  // 64 one-bits (FF stuffed as FF 00): no Huffman code is that long
  const std::size_t mid = scan_middle(jpg);
  for (int i = 0; i < 8; ++i) {
    jpg.insert(jpg.begin() + static_cast<std::ptrdiff_t>(mid), {0xFF, 0x00});
  }
  return jpg;
}

Bytes lost_dht_marker(Bytes jpg) {  // the FF of the first DHT marker lost: its table is skipped
  const std::size_t dht = testing::jpeg_segment(jpg, 0xC4);
  EXPECT_GT(dht, 0u);
  jpg[dht] = 0x00;
  return jpg;
}

// The JFIF APP0 segment replaced by an Adobe APP14 one with transform code 7, so that libjpeg
// has to guess the colour space (JFIF would have told it).
Bytes unknown_adobe_transform(Bytes jpg) {
  const std::size_t app0 = testing::jpeg_segment(jpg, 0xE0);
  EXPECT_EQ(app0, 2u);
  const std::size_t app0_end = app0 + 2 + ((std::size_t{jpg[app0 + 2]} << 8) | jpg[app0 + 3]);
  const Bytes app14 = {0xFF, 0xEE, 0x00, 0x0E, 'A',  'd',  'o',  'b',
                       'e',  0x00, 0x64, 0x00, 0x00, 0x00, 0x00, 0x07};
  jpg.erase(jpg.begin() + static_cast<std::ptrdiff_t>(app0),
            jpg.begin() + static_cast<std::ptrdiff_t>(app0_end));
  jpg.insert(jpg.begin() + 2, app14.begin(), app14.end());
  return jpg;
}

struct Damage {
  const char* fixture;
  const char* what;
  std::function<Bytes(Bytes)> apply;
  const char* reason;  // libjpeg's words for it
};

const Damage kFileDamage[] = {
    {"jpeg/color444_odd.jpg", "flipped run", flip_run, "extraneous bytes before marker 0xd9"},
    {"jpeg/gray.jpg", "flipped run", flip_run, "extraneous bytes before marker 0xd9"},
    {"jpeg/progressive.jpg", "flipped run", flip_run, "extraneous bytes before marker"},
    {"jpeg/color420.jpg", "repeated run", repeat_run, "extraneous bytes before marker 0xd9"},
    {"jpeg/color420.jpg", "zeroed run", zero_run, "premature end of data segment"},
    {"jpeg/color420.jpg", "run of ones", all_ones, "bad Huffman code"},
    {"jpeg/color420.jpg", "lost DHT marker", lost_dht_marker,
     "extraneous bytes before marker 0xc4"},
    {"jpeg/color420.jpg", "Adobe transform 7", unknown_adobe_transform,
     "Unknown Adobe color transform code 7"},
};

TEST(JpegDamage, FileDecoderRefusesDamagedDataNamingTheFile) {
  for (const Damage& d : kFileDamage) {
    SCOPED_TRACE(std::string(d.fixture) + ": " + d.what);
    const Bytes good = testing::file_bytes(vision_fixture(d.fixture));
    ASSERT_TRUE(codecs::decode_image(good, d.fixture).is_ok());
    const std::string path = ::testing::TempDir() + "damaged.jpg";
    ASSERT_TRUE(codecs::write_file_bytes(path, d.apply(good)).is_ok());
    const Result<vision::RgbImage> r = codecs::read_image_file(path);
    std::remove(path.c_str());
    ASSERT_EQ(r.status().code(), StatusCode::kDataLoss) << r.status().to_string();
    EXPECT_EQ(r.status().message().rfind(path + ": corrupt JPEG: ", 0), 0u) << r.status().message();
    EXPECT_NE(r.status().message().find(d.reason), std::string::npos) << r.status().message();
  }
}

constexpr int kFrameWidth = 70, kFrameHeight = 38;  // tests/fixtures/vision/preprocess/jpeg4*.jpg

struct Frame {
  std::vector<std::uint8_t> rgb = std::vector<std::uint8_t>(kFrameWidth * kFrameHeight * 3);
  vision::MutableImageView view() {
    return {rgb.data(), kFrameWidth, kFrameHeight, kFrameWidth * 3};
  }
};

const Damage kFrameDamage[] = {
    {"preprocess/jpeg420.jpg", "flipped run", flip_run, "extraneous bytes before marker 0xd9"},
    {"preprocess/jpeg422.jpg", "flipped run", flip_run, "extraneous bytes before marker 0xd9"},
    {"preprocess/jpeg420.jpg", "repeated run", repeat_run, "extraneous bytes before marker 0xd9"},
    {"preprocess/jpeg420.jpg", "run of ones", all_ones, "bad Huffman code"},
    {"preprocess/jpeg420.jpg", "lost DHT marker", lost_dht_marker,
     "extraneous bytes before marker 0xc4"},
    {"preprocess/jpeg420.jpg", "Adobe transform 7", unknown_adobe_transform,
     "Unknown Adobe color transform code 7"},
};

TEST(JpegDamage, MjpegDecoderRefusesDamagedFramesAndDecodesTheNext) {
  Result<vision::MjpegDecoder> decoder = vision::MjpegDecoder::create({kFrameWidth, kFrameHeight});
  ASSERT_TRUE(decoder.is_ok()) << decoder.status().to_string();
  for (const Damage& d : kFrameDamage) {
    SCOPED_TRACE(std::string(d.fixture) + ": " + d.what);
    const Bytes good = testing::file_bytes(vision_fixture(d.fixture));
    Frame want, got;
    ASSERT_TRUE(decoder->decode(good.data(), good.size(), want.view()).is_ok());
    const Bytes bad = d.apply(good);
    const Status s = decoder->decode(bad.data(), bad.size(), got.view());
    ASSERT_EQ(s.code(), StatusCode::kDataLoss) << s.to_string();
    EXPECT_EQ(s.message().rfind("corrupt MJPEG frame: ", 0), 0u) << s.message();
    EXPECT_NE(s.message().find(d.reason), std::string::npos) << s.message();
    ASSERT_TRUE(decoder->decode(good.data(), good.size(), got.view()).is_ok());
    EXPECT_EQ(got.rgb, want.rgb);
  }
}

// The warnings that stay harmless: libjpeg decodes exactly the same pixels after them.
Bytes jfif_version_2(Bytes jpg) {  // APP0 "JFIF\0" major version 2 (JWRN_JFIF_MAJOR)
  const std::size_t app0 = testing::jpeg_segment(jpg, 0xE0);
  EXPECT_GT(app0, 0u);
  jpg[app0 + 9] = 2;
  return jpg;
}

Bytes sequential_se_zero(Bytes jpg) {  // SOS Se = 0 in a baseline scan (JWRN_NOT_SEQUENTIAL)
  const std::size_t data = testing::jpeg_scan_data_start(jpg);
  EXPECT_GT(data, 0u);
  jpg[data - 2] = 0;
  return jpg;
}

TEST(JpegDamage, HarmlessWarningsDecodeToTheSamePixels) {
  for (const auto& quirk : {jfif_version_2, sequential_se_zero}) {
    for (const char* name : {"jpeg/color420.jpg", "jpeg/gray.jpg"}) {
      SCOPED_TRACE(name);
      const Bytes good = testing::file_bytes(vision_fixture(name));
      const Result<vision::RgbImage> want = codecs::decode_image(good, name);
      const Result<vision::RgbImage> got = codecs::decode_image(quirk(good), name);
      ASSERT_TRUE(want.is_ok());
      ASSERT_TRUE(got.is_ok()) << got.status().to_string();
      ASSERT_EQ(got->row_stride() * static_cast<std::size_t>(got->height()),
                want->row_stride() * static_cast<std::size_t>(want->height()));
      EXPECT_TRUE(
          std::equal(got->data(), got->data() + got->row_stride() * got->height(), want->data()));
    }
    Result<vision::MjpegDecoder> decoder =
        vision::MjpegDecoder::create({kFrameWidth, kFrameHeight});
    ASSERT_TRUE(decoder.is_ok());
    const Bytes good = testing::file_bytes(vision_fixture("preprocess/jpeg420.jpg"));
    const Bytes odd = quirk(good);
    Frame want, got;
    ASSERT_TRUE(decoder->decode(good.data(), good.size(), want.view()).is_ok());
    const Status s = decoder->decode(odd.data(), odd.size(), got.view());
    ASSERT_TRUE(s.is_ok()) << s.to_string();
    EXPECT_EQ(got.rgb, want.rgb);
  }
}

}  // namespace
}  // namespace panonav
