// SPDX-License-Identifier: Apache-2.0
// What a real dual-fisheye 360 camera does to the light that the renderer computes, so that a
// network trained on the renders meets the same artefacts on the robot. Two lenses look along
// the camera's +y and -y axes (azimuth +90 and -90 degrees); their images are stitched along the
// meridians at azimuth 0 and 180 degrees, where both lenses are at 90 degrees off axis.
//
// Order (docs/RENDERING.md): on the exposed linear image, before the tone curve, as in the
// camera: vignetting, the seam (exposure and colour mismatch, parallax, blur), optical blur,
// tint, then sensor noise (shot noise grows with the signal, read noise does not, so noise is
// added to linear values the way a sensor adds it); after the tone curve and sRGB, the JPEG
// round trip. Only colour is touched: depth and labels stay exact.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "panonav/status.hpp"

namespace panonav::scenegen {

struct CameraEffects {
  // Sensor noise on exposed linear values (1 = white): variance shot_noise * x + read_noise^2
  // per channel, 70 % of it shared by the three channels.
  float shot_noise = 0.0f;
  float read_noise = 0.0f;
  // Angles are in degrees of the panorama (360 across), so that an effect drawn once looks the
  // same at any resolution. Optical blur: the Gaussian's standard deviation (wraps around
  // horizontally and over the poles).
  float blur_sigma_deg = 0.0f;
  // Brightness lost at 90 degrees from the nearer lens axis (the seam), falling off as
  // (angle / 90 degrees)^vignetting_exponent; 0 none.
  float vignetting = 0.0f;
  float vignetting_exponent = 3.0f;
  // The -y lens relative to the +y lens, per channel (each half gets the square root, so the
  // image's mean stays put).
  std::array<float, 3> seam_gain{1.0f, 1.0f, 1.0f};
  // Half-width of the band across the seam where the two lenses are blended, in degrees.
  float seam_band_deg = 3.0f;
  // Parallax: in the band each lens's image is displaced by half this angle across the seam, in
  // opposite directions, so that near objects double.
  float seam_shift_deg = 0.0f;
  // Extra Gaussian blur in the band, standard deviation.
  float seam_blur_deg = 0.0f;
  // A colour cast, per channel.
  std::array<float, 3> tint{1.0f, 1.0f, 1.0f};
  // libjpeg quality 1-100 for an encode and decode in memory; 0 none.
  int jpeg_quality = 0;
};

// Domain randomisation: every effect on, each at a strength drawn from `seed` within what small
// 360 cameras show (docs/RENDERING.md lists the ranges).
CameraEffects random_camera_effects(std::uint64_t seed);

// True when `e` changes nothing (the default).
bool is_neutral(const CameraEffects& e);

// The linear part, in place on an H x W x 3 exposed image; `noise_key` picks the noise (with
// the same key the same noise). Rows are split over `threads`, which changes no bit.
void apply_linear_effects(const CameraEffects& e, std::vector<float>& linear, int width, int height,
                          std::uint64_t noise_key, int threads = 1);

// The JPEG round trip on the H x W x 3 sRGB image, in place. Internal when libjpeg fails.
Status apply_encoded_effects(const CameraEffects& e, std::vector<std::uint8_t>& rgb, int width,
                             int height);

}  // namespace panonav::scenegen
