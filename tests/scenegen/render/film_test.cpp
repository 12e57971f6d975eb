// SPDX-License-Identifier: Apache-2.0
// The film: sRGB coding, the tone curve's white point, exposure and white balance.
#include "render/film.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace panonav::scenegen {
namespace {

TEST(RenderFilm, SrgbCodingIsTheStandardCurve) {
  EXPECT_FLOAT_EQ(srgb_to_linear(0.0f), 0.0f);
  EXPECT_NEAR(srgb_to_linear(1.0f), 1.0f, 1e-6);
  EXPECT_NEAR(srgb_to_linear(0.5f), 0.214041f, 1e-5);
  for (float x : {0.001f, 0.01f, 0.2f, 0.7f})
    EXPECT_NEAR(srgb_to_linear(linear_to_srgb(x)), x, 1e-6);
  FilmOptions f;
  f.tone_map = ToneMap::kClamp;
  std::vector<std::uint8_t> rgb;
  encode_srgb({0.0f, 1.0f, srgb_to_linear(153.0f / 255.0f), 2.0f, -1.0f, 0.0031308f}, f, rgb);
  EXPECT_EQ(rgb, (std::vector<std::uint8_t>{0, 255, 153, 255, 0, 10}));
}

TEST(RenderFilm, ReinhardReachesWhiteAtTheWhitePoint) {
  FilmOptions f;
  f.white_point = 3.0f;
  std::vector<std::uint8_t> rgb;
  encode_srgb({3.0f, 0.0f, 10.0f, 0.2f}, f, rgb);
  EXPECT_EQ(rgb[0], 255);
  EXPECT_EQ(rgb[1], 0);
  EXPECT_EQ(rgb[2], 255);
  // Below white the curve compresses: 0.2 maps below what clamping would give.
  std::vector<std::uint8_t> clamped;
  f.tone_map = ToneMap::kClamp;
  encode_srgb({0.2f}, f, clamped);
  EXPECT_LT(rgb[3], clamped[0]);
}

TEST(RenderFilm, AutomaticExposureBringsTheLogAverageToTheKey) {
  std::vector<float> grey(300, 2.5f);
  FilmOptions f;
  EXPECT_NEAR(exposure_factor(grey, f) * 2.5f, f.key, 1e-3);
  f.exposure_bias_stops = 1.0f;
  EXPECT_NEAR(exposure_factor(grey, f) * 2.5f, 2.0f * f.key, 2e-3);
  f.auto_exposure = false;
  f.manual_exposure = 0.5f;
  EXPECT_FLOAT_EQ(exposure_factor(grey, f), 1.0f);
}

TEST(RenderFilm, WhiteBalanceIsNeutralAtD65AndCastsEitherWay) {
  const auto neutral = white_balance_gains(6500.0f);
  EXPECT_NEAR(neutral[0], 1.0f, 1e-6);
  EXPECT_NEAR(neutral[2], 1.0f, 1e-6);
  const auto warm_light = white_balance_gains(4000.0f);  // balanced for warm light: bluer
  EXPECT_LT(warm_light[0], 1.0f);
  EXPECT_GT(warm_light[2], 1.0f);
  const auto cool_light = white_balance_gains(9000.0f);
  EXPECT_GT(cool_light[0], 1.0f);
  EXPECT_LT(cool_light[2], 1.0f);
}

TEST(RenderFilm, RandomOptionsAreRepeatableAndInRange) {
  const FilmOptions a = random_film_options(9), b = random_film_options(9);
  EXPECT_EQ(a.exposure_bias_stops, b.exposure_bias_stops);
  EXPECT_EQ(a.white_balance_kelvin, b.white_balance_kelvin);
  for (std::uint64_t s = 0; s < 50; ++s) {
    const FilmOptions f = random_film_options(s);
    EXPECT_LE(std::abs(f.exposure_bias_stops), 0.7f);
    EXPECT_GE(f.white_balance_kelvin, 5000.0f);
    EXPECT_LE(f.white_balance_kelvin, 8500.0f);
  }
  EXPECT_NE(random_film_options(1).white_balance_kelvin,
            random_film_options(2).white_balance_kelvin);
}

}  // namespace
}  // namespace panonav::scenegen
