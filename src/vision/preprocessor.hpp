// SPDX-License-Identifier: Apache-2.0
// Camera frame -> network input: pixel-format conversion (YUYV, NV12, RGB24, MJPEG), an optional
// dual-fisheye -> equirectangular remap, a resize to the model's input size and the scale to
// float RGB in [0, 1], H x W x 3 (the engine subtracts the mean and divides by the std itself).
// create() allocates every table and buffer; process() allocates nothing for a good frame and
// returns an error, without disturbing later frames, for a malformed one.
//
// Order of operations, which the golden tests reproduce in numpy: convert each source pixel to
// 8-bit RGB (yuv_to_rgb.hpp, libjpeg for MJPEG), remap if configured (fisheye_remap.hpp, 8-bit
// bilinear), then resize and scale in float (row_resize.hpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>

#include "base/aligned_buffer.hpp"
#include "panonav/pixel_format.hpp"
#include "panonav/preprocess.hpp"
#include "panonav/status.hpp"
#include "vision/fisheye_calibration.hpp"
#include "vision/fisheye_remap.hpp"
#include "vision/image.hpp"
#include "vision/mjpeg_decoder.hpp"
#include "vision/resize.hpp"
#include "vision/row_resize.hpp"
#include "vision/yuv_to_rgb.hpp"

namespace panonav::vision {

// The options of the public API (panonav/preprocess.hpp), under the vision code's names.
using panonav::preprocess_filter_name;
using panonav::PreprocessFilter;
using panonav::PreprocessOptions;

class Preprocessor {
 public:
  Preprocessor() = default;
  static Result<Preprocessor> create(const PreprocessOptions& options);

  const PreprocessOptions& options() const { return options_; }
  // Heap bytes create() allocated for tables, row buffers, frame buffers and the JPEG arena
  // (not counted: libjpeg's own few KiB for its decompressor object).
  std::size_t allocated_bytes() const;

  // `data`, `bytes`: one frame in the configured format (the driver buffer is read, never
  // written or kept). `out`: target_width x target_height, row stride >= target_width * 3
  // floats. Errors: InvalidArgument for a wrong output view or an MJPEG frame of another size,
  // DataLoss for a short buffer or a corrupt or truncated JPEG. A good frame allocates nothing.
  // Writes the preprocessor's row buffers, so one call at a time per Preprocessor.
  Status process(const std::uint8_t* data, std::size_t bytes, MutableFloatImageView out);

  // Bytes a raw frame must have at least: the last row may stop at its last pixel.
  std::size_t min_frame_bytes() const { return min_frame_bytes_; }

  // The YUV row converters in use (yuv_planar_kernels(): "avx2", "neon", "scalar").
  const char* yuv_isa() const { return kernels_.isa; }
  // The resize passes in use (row_resize_passes(): "avx2", "baseline").
  const char* resize_isa() const { return resizer_.isa(); }

 private:
  PreprocessOptions options_;
  std::size_t stride_ = 0;
  std::size_t min_frame_bytes_ = 0;
  YuvCoefficients coefficients_{};
  YuvPlanarKernels kernels_{};
  RowResizer resizer_;
  std::optional<FisheyeRemap> remap_;
  std::optional<MjpegDecoder> jpeg_;
  AlignedBuffer rgb_;  // the whole frame as RGB, when MJPEG or the remap needs it
  std::size_t rgb_stride_ = 0;
  int rgb_width_ = 0;  // the frame's size, or the scaled JPEG decode's
  int rgb_height_ = 0;
};

}  // namespace panonav::vision
