// SPDX-License-Identifier: Apache-2.0
// A few bytes that declare a huge image are refused from the header, before the decoder
// allocates for the declared size: the peak resident memory of the decoding process is measured
// (VmHWM, in a child process whose peak starts at its size when forked).
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>

#include "codecs/image_file.hpp"
#include "crafted_images.hpp"
#include "fixture_path.hpp"
#include "vision/mjpeg_decoder.hpp"

namespace panonav::codecs {
namespace {

using testing::Bytes;

// A field of /proc/self/status in KiB: VmHWM (peak resident set) or VmPeak (peak address
// space, which also counts memory allocated and never touched).
long status_kib(const char* field) {
  std::ifstream status("/proc/self/status");
  std::string line;
  const std::string key = std::string(field) + ":";
  while (std::getline(status, line)) {
    if (line.rfind(key, 0) == 0) return std::stol(line.substr(key.size()));
  }
  return -1;
}

struct Outcome {
  StatusCode code = StatusCode::kOk;
  std::string message;
  long peak_growth_kib = -1;     // resident
  long vm_peak_growth_kib = -1;  // address space
};

// Decodes `bytes` in a child process and reports the status and how much the child's peak
// resident memory and address space grew while it decoded.
Outcome decode_in_child(const Bytes& bytes, const std::string& name) {
  int fds[2];
  if (::pipe(fds) != 0) return {};
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(fds[0]);
    const long rss_before = status_kib("VmHWM"), vm_before = status_kib("VmPeak");
    const Result<vision::RgbImage> r = decode_image(bytes, name);
    const long rss_grew = status_kib("VmHWM") - rss_before;
    const long vm_grew = status_kib("VmPeak") - vm_before;
    const std::string report = std::to_string(static_cast<int>(r.status().code())) + " " +
                               std::to_string(rss_grew) + " " + std::to_string(vm_grew) + " " +
                               r.status().message();
    const ssize_t put = ::write(fds[1], report.data(), report.size());
    ::_exit(put == static_cast<ssize_t>(report.size()) ? 0 : 1);
  }
  ::close(fds[1]);
  std::string report;
  char buf[512];
  for (ssize_t got; (got = ::read(fds[0], buf, sizeof buf)) > 0;) report.append(buf, got);
  ::close(fds[0]);
  int wstatus = 0;
  ::waitpid(pid, &wstatus, 0);
  EXPECT_TRUE(WIFEXITED(wstatus) && WEXITSTATUS(wstatus) == 0) << "child failed: " << report;
  Outcome o;
  int code = 0;
  int consumed = 0;
  if (std::sscanf(report.c_str(), "%d %ld %ld %n", &code, &o.peak_growth_kib, &o.vm_peak_growth_kib,
                  &consumed) >= 3) {
    o.code = static_cast<StatusCode>(code);
    o.message = report.substr(static_cast<std::size_t>(consumed));
  }
  return o;
}

// Far more than the header's few bytes need, far less than any of these images would.
constexpr long kMaxGrowthKib = 32 * 1024;

struct Declared {
  unsigned width, height;
};
constexpr Declared kHuge[] = {
    {20000, 10000}, {16000, 8000}, {65500, 65500}, {8193, 4096}, {65000, 2}};

void expect_refused_unallocated(const Outcome& o, const std::string& name, Declared d) {
  const std::string size = std::to_string(d.width) + "x" + std::to_string(d.height);
  SCOPED_TRACE(name + " " + size);
  EXPECT_EQ(o.code, StatusCode::kInvalidArgument) << o.message;
  EXPECT_EQ(o.message.rfind(name + ": declares " + size + " pixels, beyond the limit of " +
                                "33554432 pixels and 16384 per side",
                            0),
            0u)
      << o.message;
  EXPECT_GE(o.peak_growth_kib, 0);
  EXPECT_LT(o.peak_growth_kib, kMaxGrowthKib) << o.message;
}

TEST(ImageSizeLimits, JpegDeclaringAHugeSizeIsRefusedBeforeAllocating) {
  for (const Declared d : kHuge) {
    const Bytes jpg = testing::progressive_gray_jpeg(d.width, d.height);
    ASSERT_LT(jpg.size(), 200u);
    expect_refused_unallocated(decode_in_child(jpg, "huge.jpg"), "huge.jpg", d);
  }
}

TEST(ImageSizeLimits, PngDeclaringAHugeSizeIsRefusedBeforeAllocating) {
  for (const Declared d : kHuge) {
    const Bytes png = testing::rgb_png_declaring(d.width, d.height);
    ASSERT_LT(png.size(), 100u);
    expect_refused_unallocated(decode_in_child(png, "huge.png"), "huge.png", d);
  }
}

// At the limit the header is accepted: these files then fail for their missing data, not for
// their size.
TEST(ImageSizeLimits, TheLimitItselfIsAccepted) {
  const Outcome j = decode_in_child(testing::progressive_gray_jpeg(8192, 4096), "max.jpg");
  EXPECT_EQ(j.code, StatusCode::kDataLoss) << j.message;
  EXPECT_NE(j.message.find("max.jpg: corrupt JPEG: Corrupt JPEG data"), std::string::npos)
      << j.message;
  const Outcome p = decode_in_child(testing::rgb_png_declaring(16384, 2048), "max.png");
  EXPECT_EQ(p.code, StatusCode::kDataLoss) << p.message;
}

// libpng allocates an ancillary chunk's declared length before reading it, and only warns
// when that is beyond its chunk limit: 195 bytes declaring a 486 MB eXIf chunk (found by
// fuzz_png) made it reserve 486 MB. The decoder skips every ancillary chunk unread.
TEST(ImageSizeLimits, PngAncillaryChunksCannotMakeLibpngAllocate) {
  for (const char* type : {"eXIf", "iCCP", "zTXt", "iTXt", "tEXt", "sPLT"}) {
    SCOPED_TRACE(type);
    const Bytes good = testing::file_bytes(testing::vision_fixture("png/rgb8.png"));
    ASSERT_GT(good.size(), 33u);
    Bytes png(good.begin(), good.begin() + 33);  // signature and IHDR
    testing::put_be32(&png, 400000000);          // declared length, then only 16 bytes
    png.insert(png.end(), type, type + 4);
    png.insert(png.end(), 16, 'x');
    const Outcome o = decode_in_child(png, "big_chunk.png");
    EXPECT_EQ(o.code, StatusCode::kDataLoss) << o.message;
    EXPECT_GE(o.vm_peak_growth_kib, 0);
    EXPECT_LT(o.vm_peak_growth_kib, 64 * 1024) << o.message;
    // A file whose ancillary chunks are skipped still decodes to the same pixels.
    Bytes with_text(good.begin(), good.begin() + 33);
    testing::put_png_chunk(&with_text, type, Bytes(100, 'y'));
    with_text.insert(with_text.end(), good.begin() + 33, good.end());
    const Result<vision::RgbImage> a = decode_image(good, "a.png");
    const Result<vision::RgbImage> b = decode_image(with_text, "b.png");
    ASSERT_TRUE(a.is_ok() && b.is_ok()) << b.status().to_string();
    EXPECT_TRUE(std::equal(a->data(), a->data() + a->row_stride() * a->height(), b->data()));
  }
}

// A damaged IHDR is corrupt, whatever size it declares.
TEST(ImageSizeLimits, PngHeaderWithABadCrcIsCorruptNotTooLarge) {
  Bytes png = testing::rgb_png_declaring(20000, 10000);
  png[29] ^= 1;  // IHDR's CRC
  const Result<vision::RgbImage> r = decode_image(png, "crc.png");
  EXPECT_EQ(r.status().code(), StatusCode::kDataLoss) << r.status().to_string();
}

// libjpeg's working memory is capped: a progressive image that needs more is refused.
TEST(ImageSizeLimits, JpegDecoderMemoryIsCapped) {
  const Bytes jpg =
      testing::file_bytes(testing::vision_fixture("preprocess/jpeg_progressive_1920x960.jpg"));
  ASSERT_FALSE(jpg.empty());
  ASSERT_TRUE(decode_image(jpg, "p.jpg").is_ok());
  ImageLimits tight;
  tight.max_decoder_bytes = 4 << 20;  // its coefficients alone take 5.6 MB
  const Result<vision::RgbImage> r = decode_image(jpg, "p.jpg", tight);
  EXPECT_EQ(r.status().code(), StatusCode::kResourceExhausted) << r.status().to_string();
  EXPECT_NE(r.status().message().find("p.jpg: decoding this 1920x960 JPEG needs more than the " +
                                      std::to_string(4 << 20) + " bytes"),
            std::string::npos)
      << r.status().message();
}

// Every scan is a pass over the whole image: a file of thousands of tiny scans would take
// minutes at a large declared size, so the count is bounded, in both decoders.
TEST(ImageSizeLimits, ProgressiveScansAreBounded) {
  const Bytes ok = testing::progressive_gray_jpeg(8, 8, 100);
  const Bytes too_many = testing::progressive_gray_jpeg(8, 8, 101);
  const Result<vision::RgbImage> a = decode_image(ok, "scans.jpg");
  ASSERT_TRUE(a.is_ok()) << a.status().to_string();
  const Result<vision::RgbImage> b = decode_image(too_many, "scans.jpg");
  EXPECT_EQ(b.status().code(), StatusCode::kInvalidArgument) << b.status().to_string();
  EXPECT_NE(b.status().message().find("scans.jpg: more than 100 progressive scans"),
            std::string::npos)
      << b.status().message();

  Result<vision::MjpegDecoder> d = vision::MjpegDecoder::create({8, 8, true});
  ASSERT_TRUE(d.is_ok()) << d.status().to_string();
  std::uint8_t rgb[8 * 8 * 3];
  const vision::MutableImageView view{rgb, 8, 8, 8 * 3};
  const Status s = d->decode(ok.data(), ok.size(), view);
  ASSERT_TRUE(s.is_ok()) << s.to_string();
  const Status t = d->decode(too_many.data(), too_many.size(), view);
  EXPECT_EQ(t.code(), StatusCode::kInvalidArgument) << t.to_string();
  EXPECT_NE(t.message().find("more than 100 progressive scans"), std::string::npos) << t.message();
}

}  // namespace
}  // namespace panonav::codecs
