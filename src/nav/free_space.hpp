// SPDX-License-Identifier: Apache-2.0
// Free-space sectors from one equirectangular depth map and its label map: every pixel with
// depth becomes a point in the robot frame, floor points are free ground, other points within
// the robot's height band are obstacles, and each azimuth sector reports a robust nearest
// obstacle range or the farthest floor seen (docs/SECTORS.md).
#pragma once

#include <cstdint>
#include <vector>

#include "nav/free_space_options.hpp"
#include "nav/temporal_filter.hpp"
#include "panonav/sectors.hpp"
#include "panonav/status.hpp"
#include "vision/image.hpp"

namespace panonav::nav {

class FreeSpace {
 public:
  // Builds the look-up tables for width x height maps; the only place that allocates.
  static Result<FreeSpace> create(const FreeSpaceOptions& options, int width, int height);

  // Fills out.count, out.angle_increment_rad and out.sectors[0, count); leaves the timestamp and
  // sequence to the caller. With temporal_alpha < 1 the result is filtered against the previous
  // successful compute() (nav/temporal_filter.hpp). Maps of another size than create() was given
  // are refused; depth that is NaN, infinite or <= 0 is not evidence of anything. Allocates
  // nothing.
  Status compute(vision::DepthView depth, vision::LabelView labels, SectorScan& out);

  // Forgets the previous frame (after a gap in the stream, say), so the next scan is unfiltered.
  void reset_history() { previous_.count = 0; }

  const FreeSpaceOptions& options() const { return options_; }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  static constexpr std::uint16_t kNoBucket = 0xFFFF;

  FreeSpaceOptions options_;
  int width_ = 0;
  int height_ = 0;
  bool has_offset_ = false;
  float inv_increment_ = 0.0f;

  // Per pixel, row-major: the unit ray in the robot frame, its horizontal length and the sector
  // its direction falls in.
  std::vector<float> ray_x_, ray_y_, ray_z_, ray_h_;
  std::vector<std::uint16_t> ray_sector_;
  std::vector<float> edge_cos_, edge_sin_;  // sector edge directions, for offset cameras
  std::vector<float> footprint_extent_;     // per sector, 0 without a footprint

  // Per-frame scratch, sized at create(): a counting sort of point ranges by bucket
  // (2 * sector + 0 for obstacles, + 1 for floor) so each sector's percentile is exact.
  std::vector<std::uint16_t> tag_;
  std::vector<float> range_;
  std::vector<float> sorted_;
  std::vector<int> bucket_count_;
  std::vector<int> bucket_pos_;
  std::vector<int> valid_count_;
  SectorScan previous_;  // count 0: no history
};

}  // namespace panonav::nav
