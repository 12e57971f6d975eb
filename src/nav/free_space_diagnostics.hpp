// SPDX-License-Identifier: Apache-2.0
// What FreeSpace::compute() measured besides the sectors (docs/SECTORS.md, "Diagnostics"): the
// depth scale it fitted and applied, the mount self-check, and which evidence decided each
// sector. Fixed size, so it is refreshed every frame without allocating; for the daemon's stats
// line and `panonav sectors --json`.
#pragma once

#include <array>
#include <limits>

#include "nav/sector_fusion.hpp"
#include "panonav/sectors.hpp"

namespace panonav::nav {

inline constexpr float kNoValue = std::numeric_limits<float>::quiet_NaN();

struct MountHealth {
  bool fitted = false;  // this frame had enough floor points for a plane fit
  // The camera's height above the floor plane fitted to the *unscaled* depth: meaningful only
  // for a model whose depth is metric (the scale fit absorbs any height error otherwise).
  float height_m = kNoValue;
  float roll_rad = kNoValue;     // the mount's roll and pitch implied by the fitted floor normal
  float pitch_rad = kNoValue;    // (independent of the depth scale)
  float plane_rms_m = kNoValue;  // scaled floor points' RMS distance from the fitted plane
  int points = 0;
  bool disagrees = false;      // this frame's fit is beyond the mount_check tolerances
  int suspect_frames = 0;      // consecutive fitted frames that disagreed
  bool mount_suspect = false;  // suspect_frames >= mount_check_frames: knocked or misconfigured
};

struct FreeSpaceDiagnostics {
  float depth_scale = 1.0f;          // applied to every depth this frame
  float depth_scale_raw = kNoValue;  // this frame's fit before bounds and smoothing; NaN: none
  float scale_residual = kNoValue;   // median |ratio / fit - 1| over the samples
  int scale_pixels = 0;              // confident floor samples the fit used
  MountHealth mount;
  int sectors = 0;  // entries in use below
  std::array<SectorSource, kMaxSectors> source{};
  // Per sector: the boundary's range (+inf: floor to the horizon; NaN: no boundary column) and
  // the scaled depth's obstacle range (NaN: too few obstacle points).
  std::array<float, kMaxSectors> boundary_m{};
  std::array<float, kMaxSectors> depth_obstacle_m{};
};

}  // namespace panonav::nav
