// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: arbitrary bytes as a PNG file (platform/codecs/png_codec.cpp). Beyond "no
// crash, no sanitizer report" it checks the decoder's promises: a failure has one of the
// documented codes and names the file; an accepted image is within the limits and its rows are
// the image's size. Built with FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION, the decoder ignores
// chunk CRCs and zlib's checksum, so that mutations get past the chunk they change.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>

#include "codecs/image_codecs.hpp"

namespace {

void check(bool ok) {
  if (!ok) std::abort();
}

// Smaller than the production limits so that each run stays fast; the checks are the same code.
panonav::codecs::ImageLimits fuzz_limits() {
  panonav::codecs::ImageLimits l;
  l.max_pixels = 1 << 20;
  l.max_side = 4096;
  return l;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using panonav::StatusCode;
  static const panonav::codecs::ImageLimits limits = fuzz_limits();
  const panonav::Result<panonav::vision::RgbImage> image =
      panonav::codecs::detail::decode_png(std::span(data, size), "fuzz.png", limits);
  if (image.is_ok()) {
    check(image->width() > 0 && image->height() > 0);
    check(panonav::codecs::detail::fits_limits(static_cast<std::uint64_t>(image->width()),
                                               static_cast<std::uint64_t>(image->height()),
                                               limits));
    check(image->row_stride() >= static_cast<std::size_t>(image->width()) * 3);
  } else {
    const StatusCode c = image.status().code();
    check(c == StatusCode::kDataLoss || c == StatusCode::kInvalidArgument ||
          c == StatusCode::kResourceExhausted);
    check(image.status().message().rfind("fuzz.png: ", 0) == 0);
  }
  return 0;
}
