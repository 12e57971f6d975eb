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
#include "panonav/status.hpp"
#include "vision/fisheye_calibration.hpp"
#include "vision/fisheye_remap.hpp"
#include "vision/image.hpp"
#include "vision/mjpeg_decoder.hpp"
#include "vision/resize.hpp"
#include "vision/row_resize.hpp"
#include "vision/yuv_to_rgb.hpp"

namespace panonav::vision {

// kAuto picks per axis: area when that axis shrinks (every source pixel counts once, no
// aliasing), bilinear when it grows or stays. kBicubic is Keys' cubic with a = -0.75, the
// kernel of OpenCV's INTER_CUBIC and PyTorch's bicubic (see docs/CAMERA.md on what the FreDSNet
// authors' resize really does).
enum class PreprocessFilter : std::uint8_t { kAuto, kArea, kBilinear, kBicubic };

const char* preprocess_filter_name(PreprocessFilter filter);

struct PreprocessOptions {
  PixelFormat format = PixelFormat::kYuyv;
  int width = 0;  // the frame (for a dual-fisheye camera, the whole sensor image)
  int height = 0;
  // Bytes between rows of the first plane (NV12's chroma plane uses the same stride and starts
  // right after height rows); 0 means the minimum: width * 3 (RGB24), width * 2 (YUYV), width
  // (NV12). Ignored for MJPEG.
  std::size_t row_stride = 0;
  YuvRange yuv_range = YuvRange::kLimited;  // YUYV and NV12 only
  int target_width = 512;
  int target_height = 256;
  PreprocessFilter filter = PreprocessFilter::kAuto;
  // Dual-fisheye input: remap to an equirectangular panorama of equirect_width x
  // equirect_width / 2 before resizing. 0: twice the target width, at most the frame width
  // (the remap samples bilinearly, so it oversamples by 2 and leaves the area filter the rest).
  std::optional<FisheyeCalibration> fisheye;
  int equirect_width = 0;
  bool allow_progressive_jpeg = false;  // see MjpegDecoderOptions
  // MJPEG only, not with fisheye: let libjpeg decode at 1/2, 1/4 or 1/8 size (the smallest
  // that still has at least the target's width and height) before the resize. About a quarter
  // faster for 1920x960 -> 512x256 (entropy decoding, which it cannot skip, dominates); the
  // scaled IDCT is a low-pass filter of its own, so the result is close to, but not the same
  // as, the full decode's (docs/CAMERA.md).
  bool mjpeg_dct_downscale = false;
  // The instruction set of the conversion and resize loops, so that a caller with an ISA of its
  // own (the engine's --isa) can use it here too; unset: kernels::selected_isa_or_scalar()
  // (PANONAV_ISA, else the best this CPU runs). Every choice gives the same bytes.
  std::optional<kernels::Isa> isa;
};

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
