// SPDX-License-Identifier: Apache-2.0
// The calibration of a dual-fisheye camera (two back-to-back lenses on one sensor image) and its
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

#include <string>
#include <string_view>

#include "panonav/status.hpp"

namespace panonav::vision {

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

}  // namespace panonav::vision
