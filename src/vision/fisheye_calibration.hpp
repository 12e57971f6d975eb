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

#include "panonav/preprocess.hpp"

namespace panonav::vision {

// The public types and functions (panonav/preprocess.hpp), under the vision code's names.
using panonav::FisheyeCalibration;
using panonav::FisheyeLens;
using panonav::load_fisheye_calibration;
using panonav::parse_fisheye_calibration;
using panonav::validate_fisheye_calibration;

}  // namespace panonav::vision
