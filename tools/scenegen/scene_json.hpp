// SPDX-License-Identifier: Apache-2.0
// The per-scene ground-truth JSON (format in docs/SCENEGEN.md). Numbers are printed with a fixed
// format so that the same scene always gives the same bytes.
#pragma once

#include <string>
#include <vector>

#include "json_text.hpp"
#include "scene.hpp"
#include "sector_truth.hpp"

namespace panonav::scenegen {

// The "sectors" member (the last one of a scene's JSON, with its closing newline).
void append_sectors_json(JsonText& j, const SectorTruthOptions& options,
                         const std::vector<SectorTruth>& sectors);

std::string scene_json(const Scene& scene, int width, int height, const SectorTruthOptions& options,
                       const std::vector<SectorTruth>& sectors);

}  // namespace panonav::scenegen
