// SPDX-License-Identifier: Apache-2.0
// The sample scenes of data/scenes for the daemon's tests: RGB bytes as a camera would deliver
// them, the ground truth, and the tiny test model.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "codecs/image_file.hpp"
#include "eval/scene_meta.hpp"

namespace panonav_test {

inline const std::string kScenes = std::string(PANONAV_SOURCE_DIR) + "/data/scenes";
inline const std::string kTinyModel =
    std::string(PANONAV_FIXTURE_DIR) + "/parity/tiny18/model.safetensors";
inline constexpr int kSceneCount = 8;

inline std::string scene_path(int i, const char* suffix) {
  char name[32];
  std::snprintf(name, sizeof name, "/%06d%s", i, suffix);
  return kScenes + name;
}

// Tightly packed RGB24, 512 x 256.
inline std::vector<std::uint8_t> scene_rgb(int i) {
  auto image = panonav::codecs::read_image_file(scene_path(i, "_rgb.png"));
  if (!image) return {};
  const std::size_t n = image->row_stride() * static_cast<std::size_t>(image->height());
  return {image->data(), image->data() + n};
}

}  // namespace panonav_test
