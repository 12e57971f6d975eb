// SPDX-License-Identifier: Apache-2.0
// MjpegDecoder for builds without libjpeg (PANONAV_WITH_IMAGE_IO=OFF): the same API, answering
// Unsupported, so that callers need no #ifdef.
#include "vision/mjpeg_decoder.hpp"

namespace panonav::vision {

namespace detail {
struct MjpegState {};
}  // namespace detail

MjpegDecoder::MjpegDecoder() = default;
MjpegDecoder::~MjpegDecoder() = default;
MjpegDecoder::MjpegDecoder(MjpegDecoder&&) noexcept = default;
MjpegDecoder& MjpegDecoder::operator=(MjpegDecoder&&) noexcept = default;

bool MjpegDecoder::available() {
  return false;
}

std::size_t MjpegDecoder::arena_bytes(const MjpegDecoderOptions&) {
  return 0;
}

Result<MjpegDecoder> MjpegDecoder::create(const MjpegDecoderOptions&) {
  return unsupported("MJPEG decoding needs libjpeg-turbo: rebuild with PANONAV_WITH_IMAGE_IO=ON");
}

Status MjpegDecoder::decode(const std::uint8_t*, std::size_t, MutableImageView) {
  return unsupported("MJPEG decoding needs libjpeg-turbo: rebuild with PANONAV_WITH_IMAGE_IO=ON");
}

}  // namespace panonav::vision
