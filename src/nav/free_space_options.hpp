// SPDX-License-Identifier: Apache-2.0
// What FreeSpace needs to know about the robot and the camera, with defaults for a small indoor
// robot. Frames and conventions are defined in docs/SECTORS.md.
#pragma once

#include "panonav/free_space.hpp"
#include "panonav/status.hpp"

namespace panonav::nav {

// The options of the public API (panonav/free_space.hpp), under the nav code's names.
using panonav::Footprint;
using panonav::FreeSpaceOptions;

// Names the first option that is out of range.
Status validate(const FreeSpaceOptions& options);

}  // namespace panonav::nav
