// SPDX-License-Identifier: Apache-2.0
// MJPEG camera frames -> 8-bit RGB through libjpeg-turbo's libjpeg API, with every buffer the
// decoder needs allocated by create(): the decompressor is made once and reused, its memory
// manager serves requests from a preallocated arena (jpeg_arena_memory.hpp), its error manager
// turns libjpeg's fatal errors into a Status for the frame, and the frame is read from memory by
// our own source manager. A corrupt, truncated or wrongly sized frame fails alone; the next
// frame decodes normally.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>

#include "panonav/status.hpp"
#include "vision/image.hpp"

namespace panonav::vision {

namespace detail {
struct MjpegState;  // the libjpeg objects, defined where libjpeg is included
}

struct MjpegDecoderOptions {
  int width = 0;  // every frame must have exactly this size
  int height = 0;
  // Also size the arena for progressive (and other multi-scan) JPEG, which keeps all of its
  // DCT coefficients for the whole image: about 6 bytes per pixel more. Cameras send baseline
  // JPEG, so this is off by default; a multi-scan frame then fails with ResourceExhausted.
  bool allow_progressive = false;
  // Decode at 1 / scale_denom of the frame size (1, 2, 4 or 8) with libjpeg's scaled inverse
  // DCT, which skips most of the IDCT and upsampling work; output size is
  // ceil(width / scale_denom) x ceil(height / scale_denom).
  int scale_denom = 1;
};

class MjpegDecoder {
 public:
  MjpegDecoder();
  ~MjpegDecoder();
  MjpegDecoder(MjpegDecoder&&) noexcept;
  MjpegDecoder& operator=(MjpegDecoder&&) noexcept;

  // False when this build has no libjpeg (PANONAV_WITH_IMAGE_IO=OFF); create() then fails.
  static bool available();

  static Result<MjpegDecoder> create(const MjpegDecoderOptions& options);

  // Bytes of the arena create() allocates for `options` (reported in the docs and benchmark).
  static std::size_t arena_bytes(const MjpegDecoderOptions& options);

  // Size of the decoded image: the frame size divided by scale_denom, rounded up.
  static int output_width(const MjpegDecoderOptions& o) {
    return (o.width + o.scale_denom - 1) / o.scale_denom;
  }
  static int output_height(const MjpegDecoderOptions& o) {
    return (o.height + o.scale_denom - 1) / o.scale_denom;
  }

  // Decodes one JPEG into `dst` (the output size, row stride >= its width * 3). Grayscale JPEGs
  // come out as R = G = B. Errors: DataLoss for corrupt or truncated data (every libjpeg warning
  // that can change a pixel: mjpeg_decoder_warnings.hpp), InvalidArgument for a frame of another
  // size or of more than 100 progressive scans, Unsupported for CMYK, ResourceExhausted when the
  // arena is too small.
  // Allocates nothing when it succeeds; a failure allocates only its message.
  Status decode(const std::uint8_t* data, std::size_t bytes, MutableImageView dst);

 private:
  std::unique_ptr<detail::MjpegState> state_;
};

}  // namespace panonav::vision
