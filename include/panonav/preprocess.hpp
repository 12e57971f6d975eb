// SPDX-License-Identifier: Apache-2.0
// Camera frame -> network input: pixel-format conversion (YUYV, NV12, RGB24, MJPEG), an optional
// dual-fisheye -> equirectangular remap, a resize to the model's input size and the scale to
// float RGB in [0, 1], H x W x 3 (the engine subtracts the mean and divides by the std itself).
// create() allocates every table and buffer; process() allocates nothing for a good frame and
// returns an error, without disturbing later frames, for a malformed one (docs/CAMERA.md).
//
// The calibration of a dual-fisheye camera is (two back-to-back lenses on one sensor image) and its
// text file: one `key = value` per line, `#` starts a comment, every key below exactly once.
//
//   image_width = 1920          # the whole sensor image, pixels (integers)
//   image_height = 960
//   lens0.center_x = 480.0      # optical centre, pixels; (0, 0) is the centre of the top-left
//   lens0.center_y = 480.0      #   pixel (the OpenCV convention)
//   lens0.radius = 470.0        # pixels from the centre to the circle at fov_deg / 2
//   lens0.fov_deg = 190.0       # full field of view of the image circle, degrees
//   lens1.center_x = 1440.0     # lens 1 looks backwards
//   lens1.center_y = 480.0
//   lens1.radius = 470.0
//   lens1.fov_deg = 190.0
//   lens1.yaw_deg = 0.0         # lens 1's rotation away from exactly back-to-back: about the
//   lens1.pitch_deg = 0.0       #   vertical axis, then the horizontal, then its optical axis
//   lens1.roll_deg = 0.0
//
// Both lenses follow the equidistant model: a ray at angle theta from the optical axis lands at
// radius * theta / (fov / 2) from the centre. The parser is strict: an unknown, repeated or
// missing key, a value that is not a finite number, or one out of range is an error naming the
// file, line and key.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "panonav/image.hpp"
#include "panonav/isa.hpp"
#include "panonav/pixel_format.hpp"
#include "panonav/status.hpp"

namespace panonav {

// YUYV and NV12 only: limited ("TV", Y 16-235) or full range, BT.601 coefficients.
enum class YuvRange : std::uint8_t { kLimited, kFull };

struct FisheyeLens {
  double center_x = 0.0;  // pixels
  double center_y = 0.0;
  double radius = 0.0;  // pixels at fov_deg / 2
  double fov_deg = 0.0;
};

struct FisheyeCalibration {
  int image_width = 0;
  int image_height = 0;
  FisheyeLens lens[2];
  // Rotation of lens 1 relative to lens 0 turned by 180 degrees about the vertical axis.
  double yaw_deg = 0.0;
  double pitch_deg = 0.0;
  double roll_deg = 0.0;
};

// Parses the text of a calibration file; `name` (a path) prefixes every error message.
Result<FisheyeCalibration> parse_fisheye_calibration(std::string_view text, std::string_view name);

// Reads and parses a calibration file (start-up only: it allocates).
Result<FisheyeCalibration> load_fisheye_calibration(const std::string& path);

// The checks parse applies, for calibrations built in code.
Status validate_fisheye_calibration(const FisheyeCalibration& calibration);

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
  // own (the engine's --isa) can use it here too; unset: PANONAV_ISA, else the best this CPU
  // runs. Every choice gives the same bytes.
  std::optional<Isa> isa;
};

class Preprocessor {
 public:
  static Result<Preprocessor> create(const PreprocessOptions& options);
  Preprocessor(Preprocessor&&) noexcept;
  Preprocessor& operator=(Preprocessor&&) noexcept;
  ~Preprocessor();

  const PreprocessOptions& options() const;
  // `data`, `bytes`: one frame in the configured format (read, never written or kept). `out`:
  // target_width x target_height, row stride >= target_width * 3 floats. Errors: InvalidArgument
  // for a wrong output view or an MJPEG frame of another size, DataLoss for a short buffer or a
  // corrupt or truncated JPEG. One call at a time per Preprocessor.
  Status process(const std::uint8_t* data, std::size_t bytes, MutableFloatImageView out);
  // Bytes a raw frame must have at least: the last row may stop at its last pixel.
  std::size_t min_frame_bytes() const;
  // Heap bytes create() allocated for tables and buffers.
  std::size_t allocated_bytes() const;

 private:
  struct State;
  explicit Preprocessor(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace panonav
