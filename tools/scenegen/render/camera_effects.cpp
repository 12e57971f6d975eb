// SPDX-License-Identifier: Apache-2.0
#include "render/camera_effects.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "render/dual_fisheye_effects.hpp"
#include "render/image_filters.hpp"
#include "render/jpeg_round_trip.hpp"
#include "render/row_parallel.hpp"
#include "render/sampling.hpp"
#include "rng.hpp"

namespace panonav::scenegen {

CameraEffects random_camera_effects(std::uint64_t seed) {
  Rng rng(seed ^ 0xCA3E4AEFFEC75ull);
  CameraEffects e;
  // Noise: at mid grey (0.18) a standard deviation of 0.6-2 % of white, as a small sensor shows
  // indoors after the camera's own denoising; read noise sets the floor in the shadows.
  e.shot_noise = static_cast<float>(std::pow(10.0, rng.uniform(-3.7, -2.7)));
  e.read_noise = static_cast<float>(rng.uniform(0.001, 0.005));
  e.blur_sigma_deg = static_cast<float>(rng.uniform(0.1, 0.6));
  e.vignetting = static_cast<float>(rng.uniform(0.1, 0.45));
  e.vignetting_exponent = static_cast<float>(rng.uniform(2.0, 4.0));
  const double exposure = rng.uniform(0.85, 1.15);
  for (float& g : e.seam_gain) g = static_cast<float>(exposure * rng.uniform(0.97, 1.03));
  e.seam_band_deg = static_cast<float>(rng.uniform(1.5, 5.0));
  e.seam_shift_deg = static_cast<float>(rng.uniform(0.0, 1.5));
  e.seam_blur_deg = static_cast<float>(rng.uniform(0.3, 1.2));
  for (float& t : e.tint) t = static_cast<float>(rng.uniform(0.95, 1.05));
  e.jpeg_quality = rng.integer(60, 95);
  return e;
}

bool is_neutral(const CameraEffects& e) {
  const CameraEffects n;
  return e.shot_noise == 0.0f && e.read_noise == 0.0f && e.blur_sigma_deg == 0.0f &&
         e.vignetting == 0.0f && e.seam_gain == n.seam_gain && e.seam_shift_deg == 0.0f &&
         e.seam_blur_deg == 0.0f && e.tint == n.tint && e.jpeg_quality == 0;
}

void apply_linear_effects(const CameraEffects& e, std::vector<float>& linear, int width, int height,
                          std::uint64_t noise_key, int threads) {
  apply_vignetting(e, linear, width, height, threads);
  apply_seam(e, linear, width, height, threads);
  gaussian_blur(linear, width, height, e.blur_sigma_deg * static_cast<float>(width) / 360.0f,
                threads);
  if (e.tint != CameraEffects{}.tint) {
    for (std::size_t i = 0; i < linear.size(); ++i) linear[i] *= e.tint[i % 3];
  }
  if (e.shot_noise > 0.0f || e.read_noise > 0.0f) {
    const float read2 = e.read_noise * e.read_noise;
    // Demosaicing and the camera's denoiser leave noise mostly in brightness, less in colour:
    // the channels share kShared of their variance.
    constexpr float kShared = 0.7f;
    const float shared = std::sqrt(kShared), own = std::sqrt(1.0f - kShared);
    const auto w = static_cast<std::size_t>(width);
    parallel_rows(height, threads, [&](int v0, int v1) {
      for (std::size_t i = v0 * w; i < v1 * w; ++i) {
        PixelRng rng(hash_key(noise_key, i, 0x4015E));
        float n[4];
        rng.normal_pair(n[0], n[1]);
        rng.normal_pair(n[2], n[3]);
        for (int c = 0; c < 3; ++c) {
          float& x = linear[3 * i + c];
          const float sigma = std::sqrt(e.shot_noise * std::max(0.0f, x) + read2);
          x += sigma * (shared * n[3] + own * n[c]);
        }
      }
    });
  }
}

Status apply_encoded_effects(const CameraEffects& e, std::vector<std::uint8_t>& rgb, int width,
                             int height) {
  if (e.jpeg_quality == 0) return Status::ok();
  return jpeg_round_trip(rgb, width, height, e.jpeg_quality);
}

}  // namespace panonav::scenegen
