// SPDX-License-Identifier: Apache-2.0
// One scene to disk: DIR/NNNNNN_rgb.png, NNNNNN_depth.png, NNNNNN_labels.png and NNNNNN.json.
#pragma once

#include <cstdint>
#include <string>

#include "panonav/status.hpp"
#include "ray_caster.hpp"
#include "scene.hpp"
#include "sector_truth.hpp"

namespace panonav::scenegen {

// "000042" for 42.
std::string scene_stem(int index);

Status write_scene_files(const std::string& dir, int index, const Scene& scene,
                         const Panorama& pano, const SectorTruthOptions& options);

// Generates, renders and writes the scene of `seed` as number `index`.
Status make_scene(const std::string& dir, int index, std::uint64_t seed, int width, int height,
                  const SectorTruthOptions& options);

}  // namespace panonav::scenegen
