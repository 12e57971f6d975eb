// SPDX-License-Identifier: Apache-2.0
// From scene radiance to 8-bit sRGB, as a camera's processing would: exposure (automatic from
// the log-average luminance, shifted by a bias), white balance for a colour temperature, a tone
// curve, the sRGB transfer function. The camera effects that act on light (vignetting, seam,
// blur, noise) run between exposure and the tone curve (camera_effects.hpp).
#pragma once

#include "srgb.hpp"  // srgb_to_linear, linear_to_srgb

#include <array>
#include <cstdint>
#include <vector>

namespace panonav::scenegen {

enum class ToneMap : std::uint8_t {
  kClamp,     // linear values above 1 clip: for tests that read the encoded image back
  kReinhard,  // x (1 + x / w^2) / (1 + x) per channel: a soft shoulder that reaches 1 at x = w
};

struct FilmOptions {
  // Automatic: the image's log-average luminance is exposed to `key` (mid grey); otherwise the
  // radiance is multiplied by `manual_exposure`. Either way times 2^exposure_bias_stops.
  bool auto_exposure = true;
  float key = 0.18f;
  float manual_exposure = 1.0f;
  float exposure_bias_stops = 0.0f;
  // The colour temperature the camera balances for, against lights made for 6500 K (D65, the
  // sRGB white): below 6500 the image turns blue, above it amber. 6500 changes nothing.
  float white_balance_kelvin = 6500.0f;
  ToneMap tone_map = ToneMap::kReinhard;
  float white_point = 3.0f;  // exposed value that maps to white (kReinhard)
};

// Domain randomisation: bias within +-0.7 stops, white balance 5000-8500 K, white point 2-5.
FilmOptions random_film_options(std::uint64_t seed);

// The factor that turns radiance into exposed linear values (white = 1), from the H x W x 3
// linear image `hdr`.
float exposure_factor(const std::vector<float>& hdr, const FilmOptions& film);

// Per-channel gains for `white_balance_kelvin`, green fixed at 1.
std::array<float, 3> white_balance_gains(float kelvin);

// hdr * exposure * gains, in place.
void expose(std::vector<float>& linear, float exposure, const std::array<float, 3>& gains);

// The tone curve and the sRGB transfer function to 8 bits (rounded to nearest).
void encode_srgb(const std::vector<float>& linear, const FilmOptions& film,
                 std::vector<std::uint8_t>& rgb);

}  // namespace panonav::scenegen
