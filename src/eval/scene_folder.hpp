// SPDX-License-Identifier: Apache-2.0
// The scenes of a panonav-scenegen folder: every NNNNNN.json with its three images
// (docs/SCENEGEN.md), in index order. Load-time only: listing allocates.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "panonav/status.hpp"

namespace panonav::eval {

struct SceneFiles {
  std::string json, rgb, depth, labels;  // paths
};

// NotFound (naming the folder or the missing file) when the folder does not exist, holds no
// scene, or a scene lacks one of its files. `limit` > 0 keeps the first `limit` scenes.
Result<std::vector<SceneFiles>> list_scenes(const std::string& dir, std::size_t limit = 0);

}  // namespace panonav::eval
