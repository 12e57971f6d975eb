// SPDX-License-Identifier: Apache-2.0
// The per-scene ground-truth JSON (format in docs/SCENEGEN.md). Numbers are printed with a fixed
// format so that the same scene always gives the same bytes.
#pragma once

#include <string>
#include <vector>

#include "scene.hpp"
#include "sector_truth.hpp"

namespace panonav::scenegen {

std::string scene_json(const Scene& scene, int width, int height, const SectorTruthOptions& options,
                       const std::vector<SectorTruth>& sectors);

}  // namespace panonav::scenegen
