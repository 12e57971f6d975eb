// SPDX-License-Identifier: Apache-2.0
// What FreeSpace::compute() measured besides the sectors (docs/SECTORS.md, "Diagnostics"): the
// depth scale it fitted and applied, the mount self-check, and which evidence decided each
// sector. Fixed size, so it is refreshed every frame without allocating; for the daemon's stats
// line and `panonav sectors --json`.
#pragma once

#include "nav/sector_fusion.hpp"
#include "panonav/free_space.hpp"

namespace panonav::nav {

// The public types (panonav/free_space.hpp) under the nav code's names.
using panonav::FreeSpaceDiagnostics;
using panonav::kNoValue;
using panonav::MountHealth;

}  // namespace panonav::nav
