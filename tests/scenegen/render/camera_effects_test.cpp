// SPDX-License-Identifier: Apache-2.0
// The camera effects one by one on images whose answer is known.
#include "render/camera_effects.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <numbers>

#include "render/dual_fisheye_effects.hpp"
#include "render/jpeg_round_trip.hpp"

namespace panonav::scenegen {
namespace {

constexpr int kW = 128, kH = 64;

std::vector<float> constant(float value) {
  return std::vector<float>(kW * kH * 3, value);
}

float at(const std::vector<float>& img, int u, int v, int c = 0) {
  return img[(static_cast<std::size_t>(v) * kW + u) * 3 + c];
}

std::vector<float> gradient() {
  std::vector<float> img(kW * kH * 3);
  for (int v = 0; v < kH; ++v) {
    for (int u = 0; u < kW; ++u) {
      for (int c = 0; c < 3; ++c) {
        img[(static_cast<std::size_t>(v) * kW + u) * 3 + c] =
            0.1f + 0.8f * static_cast<float>(u) / kW * static_cast<float>(c + 1) / 3.0f;
      }
    }
  }
  return img;
}

TEST(RenderCameraEffects, NeutralEffectsChangeNothing) {
  const CameraEffects neutral;
  EXPECT_TRUE(is_neutral(neutral));
  std::vector<float> img = gradient();
  const std::vector<float> before = img;
  apply_linear_effects(neutral, img, kW, kH, 42);
  EXPECT_EQ(img, before);
  std::vector<std::uint8_t> rgb(kW * kH * 3);
  for (std::size_t i = 0; i < rgb.size(); ++i) rgb[i] = static_cast<std::uint8_t>(i * 7);
  const std::vector<std::uint8_t> rgb_before = rgb;
  ASSERT_TRUE(apply_encoded_effects(neutral, rgb, kW, kH).is_ok());
  EXPECT_EQ(rgb, rgb_before);
}

TEST(RenderCameraEffects, JpegRoundTripKeepsTheSizeAndStaysClose) {
  std::vector<std::uint8_t> rgb(kW * kH * 3);
  for (int v = 0; v < kH; ++v) {
    for (int u = 0; u < kW; ++u) {
      for (int c = 0; c < 3; ++c) {
        rgb[(static_cast<std::size_t>(v) * kW + u) * 3 + c] =
            static_cast<std::uint8_t>(40 + u + (c == 1 ? v : 0));
      }
    }
  }
  const std::vector<std::uint8_t> before = rgb;
  ASSERT_TRUE(jpeg_round_trip(rgb, kW, kH, 80).is_ok());
  ASSERT_EQ(rgb.size(), before.size());
  double error = 0.0;
  bool changed = false;
  for (std::size_t i = 0; i < rgb.size(); ++i) {
    error += std::abs(static_cast<int>(rgb[i]) - static_cast<int>(before[i]));
    changed = changed || rgb[i] != before[i];
  }
  EXPECT_TRUE(changed);
  EXPECT_LT(error / static_cast<double>(rgb.size()), 2.0);
  EXPECT_EQ(jpeg_round_trip(rgb, kW + 1, kH, 80).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(jpeg_round_trip(rgb, kW, kH, 0).code(), StatusCode::kInvalidArgument);
}

// 1 - strength (angle from the nearer lens axis / 90 degrees)^3 at pixel (u, v)'s centre.
float expected_vignetting(float strength, int u, int v) {
  const double az = std::numbers::pi * (1.0 - 2.0 * (u + 0.5) / kW);
  const double el = std::numbers::pi / 2 - std::numbers::pi * (v + 0.5) / kH;
  const double off_axis = std::acos(std::abs(std::cos(el) * std::sin(az)));
  return static_cast<float>(1.0 - strength * std::pow(off_axis / (std::numbers::pi / 2), 3.0));
}

TEST(RenderCameraEffects, VignettingIsDarkestAtTheSeamsAndNoneOnTheLensAxes) {
  CameraEffects e;
  e.vignetting = 0.4f;
  e.vignetting_exponent = 3.0f;
  std::vector<float> img = constant(1.0f);
  apply_linear_effects(e, img, kW, kH, 0);
  // Columns kW/4 and 3kW/4 look at azimuth +90 and -90 degrees (the lens axes), columns 0 and
  // kW/2 at 180 and 0 (the seams); pixel centres are half a pixel off both.
  const int mid = kH / 2;
  for (int v = 0; v < kH; v += 7) {
    for (int u = 0; u < kW; u += 5) {
      ASSERT_NEAR(at(img, u, v), expected_vignetting(0.4f, u, v), 1e-5f) << u << ", " << v;
    }
  }
  EXPECT_NEAR(at(img, kW / 4, mid), 1.0f, 0.01f);
  EXPECT_NEAR(at(img, 3 * kW / 4, mid), 1.0f, 0.01f);
  EXPECT_NEAR(at(img, kW / 2, mid), 0.6f, 0.02f);
  EXPECT_NEAR(at(img, 0, mid), 0.6f, 0.02f);
  float darkest = 1.0f, brightest = 0.0f;
  int darkest_u = -1;
  for (int u = 0; u < kW; ++u) {
    if (at(img, u, mid) < darkest) darkest = at(img, u, mid), darkest_u = u;
    brightest = std::max(brightest, at(img, u, mid));
  }
  EXPECT_TRUE(darkest_u == 0 || darkest_u == kW - 1 || darkest_u == kW / 2 ||
              darkest_u == kW / 2 - 1)
      << darkest_u;
  // Monotonic from the axis to the seam along the horizon.
  for (int u = kW / 4; u < kW / 2; ++u) EXPECT_GE(at(img, u, mid), at(img, u + 1, mid));
  // The poles are on the seam too (90 degrees from both axes).
  EXPECT_NEAR(at(img, kW / 4, 0), 0.6f, 0.02f);
}

TEST(RenderCameraEffects, NoiseHasZeroMeanAndTheSensorsSpread) {
  CameraEffects e;
  e.shot_noise = 0.01f;
  e.read_noise = 0.02f;
  std::vector<float> img = constant(0.25f);
  apply_linear_effects(e, img, kW, kH, 7);
  double sum = 0.0, sum2 = 0.0;
  for (float x : img) {
    sum += x - 0.25;
    sum2 += (x - 0.25) * (x - 0.25);
  }
  const double n = static_cast<double>(img.size());
  const double sigma = std::sqrt(0.01 * 0.25 + 0.02 * 0.02);
  EXPECT_NEAR(sum / n, 0.0, 4.0 * sigma / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(sum2 / n), sigma, 0.05 * sigma);
  // The same key, the same noise; another key, another.
  std::vector<float> again = constant(0.25f), other = constant(0.25f);
  apply_linear_effects(e, again, kW, kH, 7);
  apply_linear_effects(e, other, kW, kH, 8);
  EXPECT_EQ(img, again);
  EXPECT_NE(img, other);
}

TEST(RenderCameraEffects, BlurKeepsFlatImagesAndWrapsAround) {
  CameraEffects e;
  e.blur_sigma_deg = 3.0f;  // about a pixel at 128 wide
  std::vector<float> flat = constant(0.5f);
  apply_linear_effects(e, flat, kW, kH, 0);
  for (float x : flat) ASSERT_NEAR(x, 0.5f, 1e-5f);
  std::vector<float> dot = constant(0.0f);
  dot[(static_cast<std::size_t>(kH / 2) * kW + 0) * 3] = 1.0f;
  apply_linear_effects(e, dot, kW, kH, 0);
  double total = 0.0;
  for (float x : dot) total += x;
  EXPECT_NEAR(total, 1.0, 1e-5);
  // Column 0's light spreads to the last column, across the wrap.
  EXPECT_GT(at(dot, kW - 1, kH / 2), 0.01f);
  EXPECT_NEAR(at(dot, kW - 1, kH / 2), at(dot, 1, kH / 2), 1e-6f);
}

TEST(RenderCameraEffects, SeamMismatchSplitsTheLensesAndBlendsAtTheSeam) {
  CameraEffects e;
  e.seam_gain = {1.21f, 1.21f, 1.21f};  // lens B (-y) 21 % brighter: 1.1 against 1 / 1.1
  e.seam_band_deg = 10.0f;
  std::vector<float> img = constant(1.0f);
  apply_linear_effects(e, img, kW, kH, 0);
  const int mid = kH / 2;
  EXPECT_NEAR(at(img, kW / 4, mid), 1.0f / 1.1f, 1e-4f);  // lens A, azimuth +90
  EXPECT_NEAR(at(img, 3 * kW / 4, mid), 1.1f, 1e-4f);     // lens B, azimuth -90
  // On the seam, the mean of the two.
  const float seam = 0.5f * (at(img, kW / 2 - 1, mid) + at(img, kW / 2, mid));
  EXPECT_NEAR(seam, 0.5f * (1.1f + 1.0f / 1.1f), 0.01f);
  EXPECT_NEAR(at(img, kW / 4, 0), at(img, kW / 4, 0), 1e-6f);
  // A step at the seam doubles with parallax: the band is no longer a clean blend.
  CameraEffects shift;
  shift.seam_shift_deg = 4.0f;
  std::vector<float> step = gradient();
  const std::vector<float> before = step;
  apply_linear_effects(shift, step, kW, kH, 0);
  EXPECT_NE(step, before);
  // Far from the seam nothing moves.
  EXPECT_EQ(at(step, kW / 4, mid), at(before, kW / 4, mid));
}

TEST(RenderCameraEffects, TintScalesChannels) {
  CameraEffects e;
  e.tint = {1.0f, 0.5f, 2.0f};
  std::vector<float> img = constant(0.2f);
  apply_linear_effects(e, img, kW, kH, 0);
  EXPECT_FLOAT_EQ(at(img, 3, 3, 0), 0.2f);
  EXPECT_FLOAT_EQ(at(img, 3, 3, 1), 0.1f);
  EXPECT_FLOAT_EQ(at(img, 3, 3, 2), 0.4f);
}

TEST(RenderCameraEffects, RandomEffectsAreRepeatableAndAllOn) {
  const CameraEffects a = random_camera_effects(11), b = random_camera_effects(11);
  EXPECT_EQ(a.shot_noise, b.shot_noise);
  EXPECT_EQ(a.jpeg_quality, b.jpeg_quality);
  EXPECT_FALSE(is_neutral(a));
  for (std::uint64_t s = 0; s < 50; ++s) {
    const CameraEffects e = random_camera_effects(s);
    EXPECT_GT(e.vignetting, 0.0f);
    EXPECT_GE(e.jpeg_quality, 60);
    EXPECT_LE(e.jpeg_quality, 95);
    EXPECT_GT(e.shot_noise, 0.0f);
  }
  EXPECT_NE(random_camera_effects(1).vignetting, random_camera_effects(2).vignetting);
}

TEST(RenderCameraEffects, SeamAngleIsZeroOnTheSeamMeridians) {
  EXPECT_NEAR(seam_angle(kW / 4, kH / 2, kW, kH), std::numbers::pi / 2, 0.05);
  EXPECT_NEAR(seam_angle(3 * kW / 4, kH / 2, kW, kH), -std::numbers::pi / 2, 0.05);
  EXPECT_NEAR(seam_angle(kW / 2, kH / 2, kW, kH), 0.0, 0.03);
}

}  // namespace
}  // namespace panonav::scenegen
