// SPDX-License-Identifier: Apache-2.0
// The sRGB transfer function and its inverse, on [0, 1]: what the asset loader decodes textures
// and colours with, and what the renderer's film encodes with. One definition for both.
#pragma once

#include <algorithm>
#include <cmath>

namespace panonav::scenegen {

inline float srgb_to_linear(float v) {
  return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
}

// Clamped to [0, 1] first.
inline float linear_to_srgb(float v) {
  v = std::clamp(v, 0.0f, 1.0f);
  return v <= 0.0031308f ? v * 12.92f : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
}

}  // namespace panonav::scenegen
