// SPDX-License-Identifier: Apache-2.0
#include "render/dual_fisheye_effects.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>

#include "render/equirect.hpp"
#include "render/image_filters.hpp"
#include "render/row_parallel.hpp"

namespace panonav::scenegen {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

float smoothstep01(float x) {
  x = std::clamp(x, 0.0f, 1.0f);
  return x * x * (3.0f - 2.0f * x);
}

// Row `row` of `src` sampled at fractional column x (wrapping), linear between columns.
void sample_row(const float* row, int width, double x, float out[3]) {
  const double f = std::floor(x);
  const double t = x - f;
  const int x0 = ((static_cast<int>(f) % width) + width) % width;
  const int x1 = (x0 + 1) % width;
  for (int c = 0; c < 3; ++c) {
    out[c] = static_cast<float>((1.0 - t) * row[x0 * 3 + c] + t * row[x1 * 3 + c]);
  }
}

// seam_angle for every pixel from one sine per column and one cosine per row.
class SeamAngles {
 public:
  SeamAngles(int width, int height) : sin_az_(width), cos_el_(height) {
    for (int u = 0; u < width; ++u) {
      sin_az_[u] = camera_direction(u + 0.5, height / 2.0, width, height)[1];
    }
    for (int v = 0; v < height; ++v) {
      cos_el_[v] = std::cos(std::numbers::pi / 2 - std::numbers::pi * (v + 0.5) / height);
    }
  }
  double operator()(int u, int v) const {
    return std::asin(std::clamp(cos_el_[v] * sin_az_[u], -1.0, 1.0));
  }

 private:
  std::vector<double> sin_az_, cos_el_;
};

}  // namespace

double seam_angle(int u, int v, int width, int height) {
  const Vec3d d = camera_direction(u + 0.5, v + 0.5, width, height);
  return std::asin(std::clamp(d[1], -1.0, 1.0));
}

void apply_vignetting(const CameraEffects& e, std::vector<float>& rgb, int width, int height,
                      int threads) {
  if (e.vignetting == 0.0f) return;
  const auto w = static_cast<std::size_t>(width);
  const SeamAngles angles(width, height);
  parallel_rows(height, threads, [&](int v0, int v1) {
    for (int v = v0; v < v1; ++v) {
      for (int u = 0; u < width; ++u) {
        // The nearer lens axis is at pi/2 - |seam angle|.
        const double off_axis = std::numbers::pi / 2 - std::abs(angles(u, v));
        const double x = off_axis / (std::numbers::pi / 2);
        const auto k = static_cast<float>(1.0 - e.vignetting * std::pow(x, e.vignetting_exponent));
        float* p = &rgb[(v * w + u) * 3];
        for (int c = 0; c < 3; ++c) p[c] *= k;
      }
    }
  });
}

void apply_seam(const CameraEffects& e, std::vector<float>& rgb, int width, int height,
                int threads) {
  const bool gain = e.seam_gain[0] != 1.0f || e.seam_gain[1] != 1.0f || e.seam_gain[2] != 1.0f;
  if (!gain && e.seam_shift_deg == 0.0f && e.seam_blur_deg == 0.0f) return;
  const double band = std::max(1e-3, static_cast<double>(e.seam_band_deg) * kDeg);
  const double px_per_deg = width / 360.0;
  const auto w = static_cast<std::size_t>(width);
  float gain_a[3], gain_b[3];
  for (int c = 0; c < 3; ++c) {
    const float s = std::sqrt(std::max(e.seam_gain[c], 1e-3f));
    gain_a[c] = 1.0f / s;
    gain_b[c] = s;
  }
  std::vector<float> blurred;
  if (e.seam_blur_deg > 0.0f) {
    blurred = rgb;
    gaussian_blur(blurred, width, height, static_cast<float>(e.seam_blur_deg * px_per_deg),
                  threads);
  }
  const std::vector<float> src = rgb;
  const SeamAngles angles(width, height);
  parallel_rows(height, threads, [&](int v0, int v1) {
    for (int v = v0; v < v1; ++v) {
      const float* row = &src[v * w * 3];
      for (int u = 0; u < width; ++u) {
        const double phi = angles(u, v);
        float* out = &rgb[(v * w + u) * 3];
        // Lens B's share: 0 on A's side beyond the band, 1 on B's side.
        const float wb = smoothstep01(static_cast<float>(0.5 - 0.5 * phi / band));
        const double inside = std::max(0.0, 1.0 - std::abs(phi) / band);
        if (inside == 0.0) {
          const float* g = phi > 0.0 ? gain_a : gain_b;
          for (int c = 0; c < 3; ++c) out[c] = row[u * 3 + c] * g[c];
          continue;
        }
        const double shift = 0.5 * e.seam_shift_deg * px_per_deg * inside;
        float a[3], b[3];
        sample_row(row, width, u + shift, a);
        sample_row(row, width, u - shift, b);
        const auto blur_weight = static_cast<float>(inside);
        for (int c = 0; c < 3; ++c) {
          float x = (1.0f - wb) * gain_a[c] * a[c] + wb * gain_b[c] * b[c];
          if (!blurred.empty()) {
            const float g = (1.0f - wb) * gain_a[c] + wb * gain_b[c];
            x = (1.0f - blur_weight) * x + blur_weight * g * blurred[(v * w + u) * 3 + c];
          }
          out[c] = x;
        }
      }
    }
  });
}

}  // namespace panonav::scenegen
