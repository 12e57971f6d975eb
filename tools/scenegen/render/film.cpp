// SPDX-License-Identifier: Apache-2.0
#include "render/film.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "rng.hpp"

namespace panonav::scenegen {
namespace {

// Planck's law up to a constant factor, at wavelength `nm`.
double planck(double nm, double kelvin) {
  const double lambda = nm * 1e-9;
  constexpr double kC2 = 1.438776877e-2;  // h c / k_B, metre kelvin
  return 1.0 / (std::pow(lambda, 5.0) * (std::exp(kC2 / (lambda * kelvin)) - 1.0));
}

// Encoding without a pow() per channel: every 8-bit code's upper edge in linear light, and a
// table that gives, for each of kSteps slices of [0, 1], the code at the slice's start; the
// edges within a slice (at most a few, in the darks) are then stepped over. Exact.
struct SrgbThresholds {
  static constexpr int kSteps = 4096;
  float upper[256];  // linear value from which the code is at least k + 1 (upper[255] > 1)
  std::uint8_t start[kSteps + 1];
  SrgbThresholds() {
    for (int k = 0; k < 255; ++k) upper[k] = srgb_to_linear((k + 0.5f) / 255.0f);
    upper[255] = 2.0f;
    int code = 0;
    for (int i = 0; i <= kSteps; ++i) {
      const float x = static_cast<float>(i) / kSteps;
      while (x >= upper[code]) ++code;
      start[i] = static_cast<std::uint8_t>(code);
    }
  }
  std::uint8_t encode(float linear) const {
    if (!(linear > 0.0f)) return 0;
    if (linear >= 1.0f) return 255;
    int code = start[static_cast<int>(linear * kSteps)];
    while (linear >= upper[code]) ++code;
    return static_cast<std::uint8_t>(code);
  }
};

}  // namespace

FilmOptions random_film_options(std::uint64_t seed) {
  Rng rng(seed ^ 0xF11F11F11F11ull);
  FilmOptions f;
  f.exposure_bias_stops = static_cast<float>(rng.uniform(-0.7, 0.7));
  f.white_balance_kelvin = static_cast<float>(rng.uniform(5000.0, 8500.0));
  f.white_point = static_cast<float>(rng.uniform(2.0, 5.0));
  return f;
}

float exposure_factor(const std::vector<float>& hdr, const FilmOptions& film) {
  const float bias = std::exp2(film.exposure_bias_stops);
  if (!film.auto_exposure) return film.manual_exposure * bias;
  // delta keeps black pixels (a dark corner, a miss into a black sky) from pulling the mean of
  // logarithms to minus infinity.
  constexpr double kDelta = 1e-4;
  double sum = 0.0;
  const std::size_t n = hdr.size() / 3;
  for (std::size_t i = 0; i < n; ++i) {
    const double lum = 0.2126 * hdr[3 * i] + 0.7152 * hdr[3 * i + 1] + 0.0722 * hdr[3 * i + 2];
    sum += std::log(kDelta + std::max(0.0, lum));
  }
  const double log_average = n == 0 ? 1.0 : std::exp(sum / static_cast<double>(n));
  return static_cast<float>(film.key / std::max(log_average, kDelta)) * bias;
}

std::array<float, 3> white_balance_gains(float kelvin) {
  // Three wavelengths standing for the sRGB primaries: enough for a colour cast, which is all
  // the randomisation needs. The gain undoes what the camera believes the light to be.
  constexpr double kNm[3] = {610.0, 550.0, 465.0};
  const double t = std::clamp(static_cast<double>(kelvin), 1000.0, 40000.0);
  double g[3];
  for (int c = 0; c < 3; ++c) g[c] = planck(kNm[c], 6500.0) / planck(kNm[c], t);
  return {static_cast<float>(g[0] / g[1]), 1.0f, static_cast<float>(g[2] / g[1])};
}

void expose(std::vector<float>& linear, float exposure, const std::array<float, 3>& gains) {
  const float k[3] = {exposure * gains[0], exposure * gains[1], exposure * gains[2]};
  for (std::size_t i = 0; i < linear.size(); ++i) linear[i] *= k[i % 3];
}

void encode_srgb(const std::vector<float>& linear, const FilmOptions& film,
                 std::vector<std::uint8_t>& rgb) {
  static const SrgbThresholds table;
  rgb.resize(linear.size());
  const float w2 = film.white_point * film.white_point;
  for (std::size_t i = 0; i < linear.size(); ++i) {
    float x = std::max(0.0f, linear[i]);
    if (film.tone_map == ToneMap::kReinhard) x = x * (1.0f + x / w2) / (1.0f + x);
    rgb[i] = table.encode(x);
  }
}

}  // namespace panonav::scenegen
