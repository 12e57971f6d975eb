// SPDX-License-Identifier: Apache-2.0
#include <cmath>
#include <string>

#include "nav/footprint.hpp"
#include "nav/free_space_options.hpp"
#include "panonav/sectors.hpp"

namespace panonav::nav {
namespace {

bool finite_all(const FreeSpaceOptions& o) {
  const float v[] = {o.mount_height_m,
                     o.roll_rad,
                     o.pitch_rad,
                     o.yaw_rad,
                     o.offset_x_m,
                     o.offset_y_m,
                     o.min_obstacle_height_m,
                     o.robot_height_m,
                     o.floor_tolerance_m,
                     o.max_range_m,
                     o.percentile,
                     o.boundary_percentile,
                     o.disagreement_ratio,
                     o.unknown_ratio,
                     o.depth_scale_min,
                     o.depth_scale_max,
                     o.depth_scale_alpha,
                     o.scale_horizon_margin_rad,
                     o.self_mask_depression_rad,
                     o.mount_check_angle_rad,
                     o.mount_check_height_m};
  for (float x : v) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}

}  // namespace

Status validate(const FreeSpaceOptions& o) {
  if (!finite_all(o)) return invalid_argument("free-space options: every value must be finite");
  if (o.sectors < 1 || o.sectors > kMaxSectors) {
    return invalid_argument("sectors must be in 1.." + std::to_string(kMaxSectors) + ", got " +
                            std::to_string(o.sectors));
  }
  if (o.mount_height_m <= 0.0f) return invalid_argument("mount_height must be > 0");
  if (o.floor_tolerance_m < 0.0f) return invalid_argument("floor_tolerance must be >= 0");
  if (!(o.depth_error_fraction >= 0.0f && o.depth_error_fraction <= 1.0f)) {
    return invalid_argument("depth_error_fraction must be within 0..1");
  }
  if (o.min_obstacle_height_m < 0.0f) return invalid_argument("min_obstacle_height must be >= 0");
  if (o.robot_height_m <= o.min_obstacle_height_m) {
    return invalid_argument("robot_height must be greater than min_obstacle_height");
  }
  if (o.max_range_m <= 0.0f) return invalid_argument("max_range must be > 0");
  if (o.percentile < 0.0f || o.percentile > 50.0f) {
    return invalid_argument("percentile must be in 0..50");
  }
  if (o.min_valid_pixels < 0 || o.min_obstacle_pixels < 1 || o.min_floor_pixels < 1) {
    return invalid_argument(
        "min_valid_pixels must be >= 0, min_obstacle_pixels and min_floor_pixels >= 1");
  }
  if (o.temporal_alpha <= 0.0f || o.temporal_alpha > 1.0f) {
    return invalid_argument("temporal_alpha must be in (0, 1]");
  }
  if (o.boundary_gap_px < 0 || o.boundary_gap_px > 64 || o.boundary_bridge_px < o.boundary_gap_px ||
      o.boundary_bridge_px > 256) {
    return invalid_argument(
        "boundary_gap must be in 0..64 and boundary_bridge in boundary_gap..256");
  }
  if (o.boundary_percentile < 0.0f || o.boundary_percentile > 50.0f) {
    return invalid_argument("boundary_percentile must be in 0..50");
  }
  if (o.disagreement_ratio <= 1.0f || o.disagreement_ratio > 10.0f) {
    return invalid_argument("disagreement_ratio must be in (1, 10]");
  }
  if (o.unknown_ratio < o.disagreement_ratio || o.unknown_ratio > 100.0f) {
    return invalid_argument("unknown_ratio must be in disagreement_ratio..100");
  }
  if (!(o.depth_scale_min > 0.0f && o.depth_scale_min <= 1.0f && o.depth_scale_max >= 1.0f &&
        o.depth_scale_max <= 100.0f)) {
    return invalid_argument("depth_scale_min must be in (0, 1] and depth_scale_max in [1, 100]");
  }
  if (o.depth_scale_alpha <= 0.0f || o.depth_scale_alpha > 1.0f) {
    return invalid_argument("depth_scale_alpha must be in (0, 1]");
  }
  if (o.depth_scale_min_pixels < 3) return invalid_argument("depth_scale_min_pixels must be >= 3");
  if (o.scale_horizon_margin_rad < 0.0f || o.scale_horizon_margin_rad > 1.4f) {
    return invalid_argument("scale_horizon_margin must be in 0..80 degrees");
  }
  if (o.self_mask_depression_rad <= 0.0f || o.self_mask_depression_rad > 1.5707964f) {
    return invalid_argument("self_mask_depression must be in (0, 90] degrees");
  }
  if (o.self_mask.data != nullptr &&
      (o.self_mask.width <= 0 || o.self_mask.height <= 0 ||
       o.self_mask.row_stride < static_cast<std::size_t>(o.self_mask.width))) {
    return invalid_argument("self_mask has no size or a row stride smaller than its width");
  }
  if (o.mount_check_angle_rad <= 0.0f || o.mount_check_angle_rad > 1.0f) {
    return invalid_argument("mount_check_angle must be in (0, 57] degrees");
  }
  if (o.mount_check_height_m < 0.0f) return invalid_argument("mount_check_height must be >= 0");
  if (o.mount_check_frames < 1 || o.mount_check_frames > 100000) {
    return invalid_argument("mount_check_frames must be in 1..100000");
  }
  PANONAV_RETURN_IF_ERROR(validate_footprint(o.footprint));
  if (o.floor_label == o.ceiling_label) {
    return invalid_argument("floor_label and ceiling_label must differ");
  }
  return Status::ok();
}

}  // namespace panonav::nav
