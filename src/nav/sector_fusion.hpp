// SPDX-License-Identifier: Apache-2.0
// The per-sector decision from the two independent kinds of evidence (docs/SECTORS.md,
// "Fusion"): where the floor ends along the sector (labels and mount geometry) and the nearest
// obstacle in the scaled depth. A pure function, so the rule table is tested on its own.
#pragma once

#include <cstdint>

#include "panonav/free_space.hpp"
#include "panonav/sectors.hpp"

namespace panonav::nav {

// The public enumeration (panonav/free_space.hpp) under the nav code's names.
using panonav::sector_source_name;
using panonav::SectorSource;

struct BoundaryEvidence {
  int columns = 0;      // image columns whose boundary falls in the sector; 0: none
  float last_m = 0.0f;  // the percentile column: range of its highest floor pixel
  float next_m = 0.0f;  // and of the pixel just above (where its obstacle is at the latest)
  bool open = false;    // that column's floor reaches the horizon
};

struct DepthEvidence {
  int valid_pixels = 0;
  int obstacle_pixels = 0;
  float obstacle_m = 0.0f;  // the percentile obstacle range, when enough obstacle pixels
  // The min_obstacle_pixels-th nearest obstacle point: where the nearest thing depth sees
  // stands, with speckle below the count ignored (a chair leg among a wall's many points).
  float nearest_m = 0.0f;
  int floor_pixels = 0;  // floor-labelled points the scaled depth puts on the floor plane
};

struct FusionRules {
  float max_range_m = 10.0f;
  float disagreement_ratio = 1.5f;
  // Disagreeing ranges up to this factor apart give the nearer as an obstacle; further apart,
  // unknown. Equal to disagreement_ratio: every disagreement is unknown.
  float unknown_ratio = 4.0f;
  int min_valid_pixels = 20;
  int min_obstacle_pixels = 3;
  int min_floor_pixels = 3;
};

struct FusedSector {
  Sector sector;
  SectorSource source = SectorSource::kNoEvidence;
};

FusedSector fuse_sector(const BoundaryEvidence& boundary, const DepthEvidence& depth,
                        const FusionRules& rules);

}  // namespace panonav::nav
