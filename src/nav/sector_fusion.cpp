// SPDX-License-Identifier: Apache-2.0
#include "nav/sector_fusion.hpp"

#include <algorithm>

namespace panonav {

const char* sector_source_name(SectorSource source) {
  switch (source) {
    case SectorSource::kNoEvidence:
      return "none";
    case SectorSource::kBoundary:
      return "boundary";
    case SectorSource::kDepth:
      return "depth";
    case SectorSource::kBoth:
      return "both";
    case SectorSource::kDisagree:
      return "disagree";
  }
  return "none";
}

namespace nav {

FusedSector fuse_sector(const BoundaryEvidence& b, const DepthEvidence& d, const FusionRules& r) {
  FusedSector f;
  // Without depth in the sector neither the scale nor an obstacle above the floor can be
  // checked, so the labels alone never decide it.
  if (d.valid_pixels < r.min_valid_pixels) return f;
  const bool depth_obstacle = d.obstacle_pixels >= r.min_obstacle_pixels;
  if (b.columns == 0) {
    // No floor seen in the sector (all body, or no floor label next to it): depth may still
    // show an obstacle, but free space needs the floor seen.
    if (depth_obstacle) f = {{d.obstacle_m, SectorState::kObstacle}, SectorSource::kDepth};
    return f;
  }
  const bool boundary_free = b.open || b.last_m >= r.max_range_m;
  if (boundary_free) {
    if (depth_obstacle) {
      // Floor to the horizon yet an obstacle in depth: something above the floor the labels
      // called floor, or one overhanging it. Only depth sees it.
      f = {{d.obstacle_m, SectorState::kObstacle}, SectorSource::kDepth};
      return f;
    }
    // Free needs depth to agree that the floor is there: labels with no floor in depth (every
    // floor point off the plane, or beyond robot height) are not free.
    if (d.floor_pixels < r.min_floor_pixels) return f;
    f = {{std::min(b.last_m, r.max_range_m), SectorState::kFree}, SectorSource::kBoundary};
    return f;
  }
  if (!depth_obstacle) {
    // The floor ends there, depth sees nothing standing: a low or unseen obstacle, or a drop.
    f = {{b.last_m, SectorState::kObstacle}, SectorSource::kBoundary};
    return f;
  }
  const float last = std::max(b.last_m, 1e-3f);
  float range = d.obstacle_m;
  if (range > r.disagreement_ratio * last) {
    // Depth's percentile is far beyond where the floor ends; but a thin or small obstacle (a
    // leg, a bin) is a few of the sector's depth points, below the percentile. Depth supports
    // the boundary when enough of its points stand near it.
    range = d.nearest_m;
  }
  const float ratio = range / last;
  if (ratio > r.disagreement_ratio || ratio < 1.0f / r.disagreement_ratio) {
    // One of them is wrong. Each is support for an obstacle on its own, and the nearer is never
    // an overrun of either: depth nearer is mostly something over visible floor (a table top),
    // the boundary nearer mostly depth smearing a small object into the wall behind it. Far
    // apart, one input has failed outright and nothing says which: unknown, never free.
    f.source = SectorSource::kDisagree;
    const bool strong = ratio > r.unknown_ratio || ratio < 1.0f / r.unknown_ratio;
    if (!strong) f.sector = {std::min(range, b.last_m), SectorState::kObstacle};
    return f;
  }
  // The obstacle's foot lies between the last floor pixel and the next one up; depth is the
  // finer measure within that, but never farther than where the floor was seen to end.
  f = {{std::min(range, b.next_m), SectorState::kObstacle}, SectorSource::kBoth};
  return f;
}

}  // namespace nav
}  // namespace panonav
