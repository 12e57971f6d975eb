// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: arbitrary bytes as a JPEG file (platform/codecs/jpeg_codec.cpp) and as an
// MJPEG camera frame of a fixed size (src/vision/mjpeg_decoder.cpp and its arena memory
// manager), baseline and scaled-progressive. Beyond "no crash, no sanitizer report" it checks
// the decoders' promises: a failure has one of the documented codes and names the file (or
// says "MJPEG frame"); an accepted image is within the limits; and a camera decoder that has
// just failed on a frame decodes the next good frame to exactly the pixels it gave before.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <span>
#include <string>
#include <vector>

#include <jpeglib.h>

#include "codecs/image_codecs.hpp"
#include "vision/mjpeg_decoder.hpp"

namespace {

using panonav::Status;
using panonav::StatusCode;

void check(bool ok) {
  if (!ok) std::abort();
}

// Smaller than the production limits so that each run stays fast; the checks are the same code.
panonav::codecs::ImageLimits fuzz_limits() {
  panonav::codecs::ImageLimits l;
  l.max_pixels = 1 << 20;
  l.max_side = 4096;
  l.max_decoder_bytes = 64 << 20;
  l.max_scans = 100;
  return l;
}

// The size of most seeds (tests/fixtures/vision/jpeg), so that mutations reach the pixels.
constexpr int kFrameWidth = 40, kFrameHeight = 24;

bool documented_failure(const Status& s) {
  const StatusCode c = s.code();
  return c == StatusCode::kDataLoss || c == StatusCode::kInvalidArgument ||
         c == StatusCode::kUnsupported || c == StatusCode::kResourceExhausted;
}

// A good baseline frame, encoded once by libjpeg, that each decoder must keep decoding the same.
std::vector<std::uint8_t> encode_good_frame() {
  jpeg_compress_struct c{};
  jpeg_error_mgr err{};
  c.err = jpeg_std_error(&err);  // the default error_exit exits: fine for a fixed, valid input
  jpeg_create_compress(&c);
  unsigned char* out = nullptr;
  unsigned long out_size = 0;
  jpeg_mem_dest(&c, &out, &out_size);
  c.image_width = kFrameWidth;
  c.image_height = kFrameHeight;
  c.input_components = 3;
  c.in_color_space = JCS_RGB;
  jpeg_set_defaults(&c);
  jpeg_start_compress(&c, TRUE);
  std::vector<std::uint8_t> row(kFrameWidth * 3);
  while (c.next_scanline < c.image_height) {
    for (int i = 0; i < kFrameWidth * 3; ++i) {
      row[i] = static_cast<std::uint8_t>(i * 5 + c.next_scanline * 9);
    }
    JSAMPROW r = row.data();
    jpeg_write_scanlines(&c, &r, 1);
  }
  jpeg_finish_compress(&c);
  std::vector<std::uint8_t> bytes(out, out + out_size);
  jpeg_destroy_compress(&c);
  std::free(out);
  return bytes;
}

struct Camera {
  panonav::vision::MjpegDecoder decoder;
  std::vector<std::uint8_t> pixels, good_pixels;
  panonav::vision::MutableImageView view;
};

Camera make_camera(const panonav::vision::MjpegDecoderOptions& o,
                   const std::vector<std::uint8_t>& good) {
  using panonav::vision::MjpegDecoder;
  panonav::Result<MjpegDecoder> d = MjpegDecoder::create(o);
  check(d.is_ok());
  Camera cam{std::move(d).value(), {}, {}, {}};
  const int w = MjpegDecoder::output_width(o), h = MjpegDecoder::output_height(o);
  cam.pixels.resize(static_cast<std::size_t>(w) * h * 3);
  cam.view = {cam.pixels.data(), w, h, static_cast<std::size_t>(w) * 3};
  check(cam.decoder.decode(good.data(), good.size(), cam.view).is_ok());
  cam.good_pixels = cam.pixels;
  return cam;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const panonav::codecs::ImageLimits limits = fuzz_limits();
  static const std::vector<std::uint8_t> good = encode_good_frame();
  static Camera baseline = make_camera({kFrameWidth, kFrameHeight}, good);
  static Camera scaled = make_camera({kFrameWidth, kFrameHeight, true, 2}, good);

  const std::span<const std::uint8_t> bytes(data, size);
  const panonav::Result<panonav::vision::RgbImage> image =
      panonav::codecs::detail::decode_jpeg(bytes, "fuzz.jpg", limits);
  if (image.is_ok()) {
    check(image->width() > 0 && image->height() > 0);
    check(panonav::codecs::detail::fits_limits(static_cast<std::uint64_t>(image->width()),
                                               static_cast<std::uint64_t>(image->height()),
                                               limits));
  } else {
    check(documented_failure(image.status()));
    check(image.status().message().rfind("fuzz.jpg: ", 0) == 0);
  }

  for (Camera* cam : {&baseline, &scaled}) {
    const Status s = cam->decoder.decode(data, size, cam->view);
    if (!s.is_ok()) {
      check(documented_failure(s));
      check(s.message().find("MJPEG frame") != std::string::npos);
    }
    check(cam->decoder.decode(good.data(), good.size(), cam->view).is_ok());
    check(cam->pixels == cam->good_pixels);
  }
  return 0;
}
