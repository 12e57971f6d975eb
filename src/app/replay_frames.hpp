// SPDX-License-Identifier: Apache-2.0
// The frames `panonav replay` reads from a folder: a scenegen folder's NNNNNN_rgb.png (each with
// its NNNNNN.json ground truth when present), or else every PNG/JPEG, in file-name order.
// Load-time only.
#pragma once

#include <string>
#include <vector>

#include "panonav/status.hpp"

namespace panonav::app {

struct ReplayFrame {
  std::string image;  // path
  std::string name;   // the file name, for the summary
  std::string truth;  // path of the scene JSON, or empty
};

// NotFound naming the folder when it does not exist or holds no frame.
Result<std::vector<ReplayFrame>> list_replay_frames(const std::string& dir);

}  // namespace panonav::app
