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
                     o.percentile};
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
  PANONAV_RETURN_IF_ERROR(validate_footprint(o.footprint));
  if (o.floor_label == o.ceiling_label) {
    return invalid_argument("floor_label and ceiling_label must differ");
  }
  return Status::ok();
}

}  // namespace panonav::nav
