// SPDX-License-Identifier: Apache-2.0
#include "assets/texture_resample.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace panonav::scenegen {

namespace {

// For each output sample along one axis: the source samples it covers and their weights
// (overlap lengths, summing to one).
struct Tap {
  int first = 0;
  std::vector<float> weights;
};

std::vector<Tap> box_taps(int src, int dst) {
  std::vector<Tap> taps(static_cast<std::size_t>(dst));
  const double ratio = static_cast<double>(src) / dst;
  for (int o = 0; o < dst; ++o) {
    const double a = o * ratio;
    const double b = (o + 1) * ratio;
    Tap& t = taps[static_cast<std::size_t>(o)];
    t.first = static_cast<int>(std::floor(a));
    const int last = std::min(src - 1, static_cast<int>(std::ceil(b)) - 1);
    for (int s = t.first; s <= last; ++s) {
      const double overlap = std::min<double>(b, s + 1) - std::max<double>(a, s);
      t.weights.push_back(static_cast<float>(std::max(0.0, overlap) / ratio));
    }
  }
  return taps;
}

}  // namespace

TextureImage downscale_texture(std::string name, int width, int height,
                               std::span<const std::uint8_t> rgb, int max_side) {
  TextureImage out;
  out.name = std::move(name);
  if (width <= max_side && height <= max_side) {
    out.width = width;
    out.height = height;
    out.rgb.assign(rgb.begin(), rgb.end());
    return out;
  }
  const double scale = static_cast<double>(max_side) / std::max(width, height);
  out.width = std::clamp(static_cast<int>(std::lround(width * scale)), 1, max_side);
  out.height = std::clamp(static_cast<int>(std::lround(height * scale)), 1, max_side);

  std::array<float, 256> to_linear{};
  for (int i = 0; i < 256; ++i) to_linear[static_cast<std::size_t>(i)] = srgb_to_linear(i / 255.0f);

  // Rows first (each source row reduced to out.width), then columns.
  const std::vector<Tap> xt = box_taps(width, out.width);
  const std::vector<Tap> yt = box_taps(height, out.height);
  const std::size_t ow = static_cast<std::size_t>(out.width);
  std::vector<float> rows(static_cast<std::size_t>(height) * ow * 3, 0.0f);
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* src = rgb.data() + static_cast<std::size_t>(y) * width * 3;
    float* dst = rows.data() + static_cast<std::size_t>(y) * ow * 3;
    for (std::size_t x = 0; x < ow; ++x) {
      const Tap& t = xt[x];
      for (std::size_t k = 0; k < t.weights.size(); ++k) {
        const std::uint8_t* p = src + (static_cast<std::size_t>(t.first) + k) * 3;
        for (int c = 0; c < 3; ++c) dst[x * 3 + c] += t.weights[k] * to_linear[p[c]];
      }
    }
  }
  out.rgb.resize(static_cast<std::size_t>(out.height) * ow * 3);
  std::vector<float> acc(ow * 3);
  for (int y = 0; y < out.height; ++y) {
    std::fill(acc.begin(), acc.end(), 0.0f);
    const Tap& t = yt[static_cast<std::size_t>(y)];
    for (std::size_t k = 0; k < t.weights.size(); ++k) {
      const float* row = rows.data() + (static_cast<std::size_t>(t.first) + k) * ow * 3;
      for (std::size_t i = 0; i < ow * 3; ++i) acc[i] += t.weights[k] * row[i];
    }
    std::uint8_t* dst = out.rgb.data() + static_cast<std::size_t>(y) * ow * 3;
    for (std::size_t i = 0; i < ow * 3; ++i) {
      dst[i] = static_cast<std::uint8_t>(std::lround(linear_to_srgb(acc[i]) * 255.0f));
    }
  }
  return out;
}

}  // namespace panonav::scenegen
