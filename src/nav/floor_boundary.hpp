// SPDX-License-Identifier: Apache-2.0
// Floor-boundary ranging (docs/SECTORS.md, "Floor boundary"): per image column, the run of floor
// pixels connected to the robot, walked up from the first pixel outside the robot's body; the
// highest pixel of the run is where the floor ends, and the mount geometry (height, attitude,
// offset) alone turns its ray into a metric range. No depth is needed, except to let the walk
// cross a longer non-floor gap that depth puts on the floor plane.
#pragma once

#include <cstdint>
#include <vector>

#include "nav/sector_fusion.hpp"
#include "panonav/status.hpp"
#include "vision/image.hpp"

namespace panonav::nav {

// What the walk reads: the per-pixel tables of FreeSpace (row-major, width x height).
struct RayTables {
  int width = 0, height = 0;
  const float* x = nullptr;  // the unit ray in the robot frame
  const float* y = nullptr;
  const float* z = nullptr;
  const std::uint8_t* body = nullptr;  // non-zero: the robot's own body
  float camera_x = 0, camera_y = 0, camera_z = 0;
};

// Lets the second walk cross up to `bridge_px` non-floor pixels that the scaled depth puts on
// the floor plane.
struct FlatTest {
  vision::DepthView depth;
  float scale = 1.0f;
  float tolerance_m = 0.05f;
  float depth_error_fraction = 0.0f;
  int bridge_px = 0;
};

class FloorBoundary {
 public:
  static Result<FloorBoundary> create(int width, int height, int sectors);

  // Precomputes each column's first ground pixel outside the body (the run's start).
  void set_start_rows(const RayTables& t);

  // The walk over labels alone, crossing at most gap_px non-floor pixels.
  void walk_labels(const RayTables& t, vision::LabelView labels, std::uint8_t floor_label,
                   int gap_px);
  // Continues the columns whose run ended, crossing flat gaps as FlatTest says.
  void extend_flat(const RayTables& t, vision::LabelView labels, std::uint8_t floor_label,
                   int gap_px, const FlatTest& flat);

  // The run of column u after the last walk: rows [top, start] (top > start: no floor).
  int start_row(int u) const { return start_[static_cast<std::size_t>(u)]; }
  int top_row(int u) const { return top_[static_cast<std::size_t>(u)]; }

  // Per sector, the percentile (0..50) column's boundary. Allocates nothing.
  void sector_evidence(const RayTables& t, float percentile, int sectors, BoundaryEvidence* out);

 private:
  enum : std::uint8_t { kNoView, kWalking, kOpen, kEnded };
  template <bool kFlat>
  void walk(const RayTables& t, vision::LabelView labels, std::uint8_t floor_label, int gap_px,
            const FlatTest* flat);

  int width_ = 0, height_ = 0;
  std::vector<int> start_, top_, resume_, gap_;
  std::vector<std::uint8_t> state_, nonflat_;
  // Per column: boundary ranges and sector; per sector: a counting sort of its columns.
  std::vector<float> last_, next_;
  std::vector<int> sector_, order_, sector_count_, sector_pos_;
  std::vector<std::uint8_t> open_;
};

}  // namespace panonav::nav
