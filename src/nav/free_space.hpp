// SPDX-License-Identifier: Apache-2.0
// Free-space sectors from one equirectangular depth map and its label map (docs/SECTORS.md):
// per image column the floor connected to the robot is walked up to where it ends, and the
// mount geometry turns that into a range; the depth map's scale is fitted to the floor plane
// the mount predicts, and the scaled depth's obstacle points give a second range; each sector
// fuses the two (free only where the floor is seen and depth does not contradict it).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "nav/depth_scale.hpp"
#include "nav/floor_boundary.hpp"
#include "nav/free_space_diagnostics.hpp"
#include "nav/free_space_options.hpp"
#include "nav/temporal_filter.hpp"
#include "panonav/sectors.hpp"
#include "panonav/status.hpp"
#include "vision/image.hpp"

namespace panonav::nav {

class FreeSpace {
 public:
  // Builds the look-up tables for width x height maps and copies options.self_mask (which must
  // then be width x height) into them; the only place that allocates. The stored options()
  // keep no pointer to the caller's mask.
  static Result<FreeSpace> create(const FreeSpaceOptions& options, int width, int height);

  // Fills out.count, out.angle_increment_rad and out.sectors[0, count); leaves the timestamp and
  // sequence to the caller, and refreshes diagnostics(). With temporal_alpha < 1 the result is
  // filtered against the previous successful compute() (nav/temporal_filter.hpp); the depth
  // scale is smoothed across frames and the mount check counts frames. Maps of another size
  // than create() was given are refused; depth that is NaN, infinite or <= 0 is not evidence of
  // anything. Allocates nothing.
  Status compute(vision::DepthView depth, vision::LabelView labels, SectorScan& out);

  // The last successful compute()'s measurements.
  const FreeSpaceDiagnostics& diagnostics() const { return diag_; }

  // Forgets the previous frames (after a gap in the stream, say): the scan filter, the depth
  // scale's smoothing and the mount check's count.
  void reset_history() {
    previous_.count = 0;
    scale_.reset();
    suspect_frames_ = 0;
  }

  const FreeSpaceOptions& options() const { return options_; }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  static constexpr std::uint16_t kNoBucket = 0xFFFF;

  int collect_floor_samples(vision::DepthView depth, vision::LabelView labels);
  void classify_points(vision::DepthView depth, vision::LabelView labels, float scale);
  void check_mount(vision::DepthView depth, float scale, int samples);
  RayTables ray_tables() const;

  FreeSpaceOptions options_;
  int width_ = 0;
  int height_ = 0;
  bool has_offset_ = false;
  float inv_increment_ = 0.0f;
  int sample_step_ = 1;
  // Camera to robot, column-major (an Eigen::Matrix3f's layout: this header stays Eigen-free
  // for the components that include it without linking Eigen).
  std::array<float, 9> rotation_{};

  // Per pixel, row-major: the unit ray in the robot frame, its horizontal length, the sector
  // its direction falls in, and whether it sees the robot's body.
  std::vector<float> ray_x_, ray_y_, ray_z_, ray_h_;
  std::vector<std::uint16_t> ray_sector_;
  std::vector<std::uint8_t> body_;
  std::vector<float> edge_cos_, edge_sin_;  // sector edge directions, for offset cameras
  std::vector<float> footprint_extent_;     // per sector, 0 without a footprint

  // Per-frame scratch, sized at create(): a counting sort of obstacle point ranges by sector so
  // each sector's percentile is exact, and per sector the floor points' count.
  std::vector<std::uint16_t> tag_;
  std::vector<float> range_;
  std::vector<float> sorted_;
  std::vector<int> bucket_count_;
  std::vector<int> bucket_pos_;
  std::vector<int> valid_count_;
  std::vector<int> floor_count_;
  // Confident floor samples: their exact/predicted depth ratio and pixel; plane-fit points.
  std::vector<float> sample_ratio_, sample_tol_;
  std::vector<std::uint32_t> sample_pixel_;
  std::vector<float> sample_point_;  // x, y, z per sample
  std::vector<BoundaryEvidence> boundary_evidence_;
  FloorBoundary boundary_;

  ScaleSmoother scale_;
  int suspect_frames_ = 0;
  FreeSpaceDiagnostics diag_;
  SectorScan previous_;  // count 0: no history
};

}  // namespace panonav::nav
