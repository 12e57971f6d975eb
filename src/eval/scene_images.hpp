// SPDX-License-Identifier: Apache-2.0
// A scene's three images decoded into buffers the caller sized once: 8-bit RGB, 16-bit depth
// (1/512 m per unit, 65535 invalid, docs/SCENEGEN.md) as metres with NaN where invalid, and
// 8-bit grey class ids. Built without PANONAV_WITH_IMAGE_IO, read_scene_images returns
// Unsupported.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "eval/scene_folder.hpp"
#include "panonav/status.hpp"

namespace panonav::eval {

inline constexpr double kDepthUnitsPerMetre = 512.0;
inline constexpr std::uint16_t kInvalidDepthUnits = 65535;

struct SceneImages {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;     // width * height * 3
  std::vector<std::uint16_t> units;  // width * height, the depth file's raw values
  std::vector<float> depth;          // width * height, metres; NaN where invalid
  std::vector<std::uint8_t> labels;  // width * height

  // Sizes the buffers (width, height > 0); the only allocation.
  static SceneImages create(int width, int height) {
    SceneImages s;
    s.width = width;
    s.height = height;
    const auto n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
    s.rgb.resize(n * 3);
    s.units.resize(n);
    s.depth.resize(n);
    s.labels.resize(n);
    return s;
  }
};

// Decodes the images of `files` into `out`; each must be out.width x out.height (else
// InvalidArgument naming the file and both sizes). A depth file that is not 16-bit grey or a
// label file that is not 8-bit grey is InvalidArgument, a corrupt or truncated one DataLoss;
// every message names the file. Allocates nothing of its own (libpng allocates its state).
Status read_scene_images(const SceneFiles& files, SceneImages& out);

}  // namespace panonav::eval
