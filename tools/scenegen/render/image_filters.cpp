// SPDX-License-Identifier: Apache-2.0
#include "render/image_filters.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "render/row_parallel.hpp"

namespace panonav::scenegen {
namespace {

std::vector<float> gaussian_taps(float sigma, int radius) {
  std::vector<float> taps(2 * radius + 1);
  float sum = 0.0f;
  for (int k = -radius; k <= radius; ++k) {
    taps[k + radius] = std::exp(-0.5f * static_cast<float>(k * k) / (sigma * sigma));
    sum += taps[k + radius];
  }
  for (float& t : taps) t /= sum;
  return taps;
}

}  // namespace

void gaussian_blur(std::vector<float>& rgb, int width, int height, float sigma_px, int threads) {
  if (!(sigma_px >= 0.05f) || width <= 0 || height <= 0) return;
  const int radius = std::max(1, static_cast<int>(std::ceil(3.0f * sigma_px)));
  const std::vector<float> taps = gaussian_taps(sigma_px, radius);
  const auto w = static_cast<std::size_t>(width);
  std::vector<float> tmp(rgb.size());
  parallel_rows(height, threads, [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y) {
      const float* row = &rgb[y * w * 3];
      float* out = &tmp[y * w * 3];
      for (int x = 0; x < width; ++x) {
        float acc[3] = {0.0f, 0.0f, 0.0f};
        for (int k = -radius; k <= radius; ++k) {
          const int xx = ((x + k) % width + width) % width;
          const float t = taps[k + radius];
          for (int c = 0; c < 3; ++c) acc[c] += t * row[xx * 3 + c];
        }
        for (int c = 0; c < 3; ++c) out[x * 3 + c] = acc[c];
      }
    }
  });
  parallel_rows(height, threads, [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y) {
      for (int x = 0; x < width; ++x) {
        float acc[3] = {0.0f, 0.0f, 0.0f};
        for (int k = -radius; k <= radius; ++k) {
          int yy = y + k;
          int xx = x;
          if (yy < 0 || yy >= height) {
            // Over the pole: the mirrored row, half a turn around.
            yy = yy < 0 ? -1 - yy : 2 * height - 1 - yy;
            yy = std::clamp(yy, 0, height - 1);
            xx = (x + width / 2) % width;
          }
          const float t = taps[k + radius];
          const float* p = &tmp[(yy * w + xx) * 3];
          for (int c = 0; c < 3; ++c) acc[c] += t * p[c];
        }
        for (int c = 0; c < 3; ++c) rgb[(y * w + x) * 3 + c] = acc[c];
      }
    }
  });
}

}  // namespace panonav::scenegen
