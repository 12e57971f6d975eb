// SPDX-License-Identifier: Apache-2.0
#include "nav/free_space_keys.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>

#include "panonav/sectors.hpp"

namespace panonav::nav {
namespace {

// In double, so 90 degrees lands on the float nearest pi/2 that validate() accepts.
constexpr double kDeg = std::numbers::pi / 180.0;
// Pixel counts: a 16384 x 8192 map, far beyond any model's output.
constexpr double kMaxPixels = 1 << 27;

using O = FreeSpaceOptions;

constexpr FreeSpaceKey num(const char* name, const char* section, const char* yaml, float O::*field,
                           double scale, double lo, double hi, bool lo_open, const char* example,
                           const char* doc) {
  return {name,  section, yaml, KeyType::kNumber, field,   nullptr, nullptr,
          scale, lo,      hi,   lo_open,          example, doc};
}
constexpr FreeSpaceKey integer(const char* name, const char* yaml, int O::*field, double lo,
                               double hi, const char* example, const char* doc) {
  return {name, "sectors", yaml,  KeyType::kInteger, nullptr, field, nullptr, 1.0,
          lo,   hi,        false, example,           doc};
}
constexpr FreeSpaceKey label(const char* name, std::uint8_t O::*field, const char* example,
                             const char* doc) {
  return {name, "sectors", name,  KeyType::kLabel, nullptr, nullptr, field,
          1.0,  0.0,       255.0, false,           example, doc};
}

constexpr FreeSpaceKey kKeys[] = {
    integer("sectors", "count", &O::sectors, 1, kMaxSectors, "36", "N sectors"),
    num("mount_height", "mount", "height_m", &O::mount_height_m, 1, 0, 10, true, "1.2",
        "camera height above the floor, m"),
    num("roll_deg", "mount", "roll_deg", &O::roll_rad, kDeg, -180, 180, false, "1.5",
        "rotation about x, degrees"),
    num("pitch_deg", "mount", "pitch_deg", &O::pitch_rad, kDeg, -90, 90, false, "-4",
        "positive tips the forward axis down, degrees"),
    num("yaw_deg", "mount", "yaw_deg", &O::yaw_rad, kDeg, -180, 180, false, "90",
        "positive turns the forward axis left, degrees"),
    num("offset_x", "mount", "offset_x_m", &O::offset_x_m, 1, -10, 10, false, "0.25",
        "camera position from the robot's centre, m"),
    num("offset_y", "mount", "offset_y_m", &O::offset_y_m, 1, -10, 10, false, "-0.1",
        "camera position from the robot's centre, m"),
    num("min_obstacle_height", "sectors", "min_obstacle_height_m", &O::min_obstacle_height_m, 1, 0,
        10, false, "0.1", "lowest non-floor point that is an obstacle, m"),
    num("robot_height", "sectors", "robot_height_m", &O::robot_height_m, 1, 0, 10, true, "1.5",
        "highest point that is an obstacle, m"),
    num("floor_tolerance", "sectors", "floor_tolerance_m", &O::floor_tolerance_m, 1, 0, 1, false,
        "0.08", "how far a floor point may be off the floor plane, m"),
    num("depth_error_fraction", "sectors", "depth_error_fraction", &O::depth_error_fraction, 1, 0,
        1, false, "0.1", "expected relative depth error"),
    num("max_range", "sectors", "max_range_m", &O::max_range_m, 1, 0, 163, true, "6",
        "free distances are capped here, m"),
    num("percentile", "sectors", "percentile", &O::percentile, 1, 0, 50, false, "10",
        "low percentile of the obstacle ranges"),
    integer("min_valid_pixels", "min_valid_pixels", &O::min_valid_pixels, 0, kMaxPixels, "50",
            "fewer pixels with depth: unknown"),
    integer("min_obstacle_pixels", "min_obstacle_pixels", &O::min_obstacle_pixels, 1, kMaxPixels,
            "5", "fewer obstacle points are speckle"),
    integer("min_floor_pixels", "min_floor_pixels", &O::min_floor_pixels, 1, kMaxPixels, "7",
            "fewer floor points: no evidence of free space"),
    num("temporal_alpha", "sectors", "temporal_alpha", &O::temporal_alpha, 1, 0, 1, true, "0.25",
        "growing ranges move this fraction per frame"),
    {"footprint", "sectors", "footprint", KeyType::kFootprint, nullptr, nullptr, nullptr, 1.0, 0.0,
     0.0, false, "", "the robot's outline, m"},
    label("floor_label", &O::floor_label, "2", "the model's floor class id"),
    label("ceiling_label", &O::ceiling_label, "3", "the model's ceiling class id"),
    integer("boundary_gap", "boundary_gap", &O::boundary_gap_px, 0, 64, "1",
            "non-floor pixels a floor run crosses unconditionally"),
    integer("boundary_bridge", "boundary_bridge", &O::boundary_bridge_px, 0, 256, "20",
            "longer gaps crossed where depth puts them on the floor"),
    num("boundary_percentile", "sectors", "boundary_percentile", &O::boundary_percentile, 1, 0, 50,
        false, "20", "percentile of the sector's boundary ranges"),
    num("disagreement_ratio", "sectors", "disagreement_ratio", &O::disagreement_ratio, 1, 1, 10,
        true, "2", "boundary and depth ranges further apart disagree"),
    num("unknown_ratio", "sectors", "unknown_ratio", &O::unknown_ratio, 1, 1, 100, true, "3",
        "disagreeing ranges further apart: unknown, not the nearer"),
    num("depth_scale_min", "sectors", "depth_scale_min", &O::depth_scale_min, 1, 0, 1, true, "0.5",
        "lower bound of the depth scale fit"),
    num("depth_scale_max", "sectors", "depth_scale_max", &O::depth_scale_max, 1, 1, 100, false, "2",
        "upper bound of the depth scale fit"),
    num("depth_scale_alpha", "sectors", "depth_scale_alpha", &O::depth_scale_alpha, 1, 0, 1, true,
        "0.5", "smoothing of the log scale across frames"),
    integer("depth_scale_min_pixels", "depth_scale_min_pixels", &O::depth_scale_min_pixels, 3,
            kMaxPixels, "100", "fewer confident floor samples: no fit"),
    num("scale_horizon_margin_deg", "sectors", "scale_horizon_margin_deg",
        &O::scale_horizon_margin_rad, kDeg, 0, 80, false, "10",
        "confident floor samples lie this far below the horizon, degrees"),
    num("self_mask_depression_deg", "sectors", "self_mask_depression_deg",
        &O::self_mask_depression_rad, kDeg, 0, 90, true, "60",
        "rays further below the horizon are the body, degrees"),
    {"self_mask_image", "sectors", "self_mask_image", KeyType::kPath, nullptr, nullptr, nullptr,
     1.0, 0.0, 0.0, false, "body.png", "mask image of the robot's body (panonav mask)"},
    num("mount_check_angle_deg", "sectors", "mount_check_angle_deg", &O::mount_check_angle_rad,
        kDeg, 0, 57, true, "5", "implied roll or pitch further off disagrees, degrees"),
    num("mount_check_height", "sectors", "mount_check_height_m", &O::mount_check_height_m, 1, 0, 10,
        false, "0.1", "implied height further off disagrees, m; 0: off"),
    integer("mount_check_frames", "mount_check_frames", &O::mount_check_frames, 1, 100000, "20",
            "consecutive disagreeing frames before mount_suspect"),
};

}  // namespace

std::span<const FreeSpaceKey> free_space_keys() {
  return kKeys;
}

const FreeSpaceKey* find_free_space_key(std::string_view name) {
  for (const FreeSpaceKey& k : kKeys) {
    if (name == k.name) return &k;
  }
  return nullptr;
}

const FreeSpaceKey* find_free_space_yaml_key(std::string_view section, std::string_view name) {
  for (const FreeSpaceKey& k : kKeys) {
    if (section == k.yaml_section && name == k.yaml_name) return &k;
  }
  return nullptr;
}

bool free_space_key_in_range(const FreeSpaceKey& key, double value) {
  if (!std::isfinite(value) || value < key.lo || value > key.hi) return false;
  if (key.lo_open && value == key.lo) return false;
  // Integer keys take whole numbers only.
  return key.type == KeyType::kNumber || value == std::floor(value);
}

std::string free_space_key_range(const FreeSpaceKey& key) {
  char b[96];
  std::snprintf(b, sizeof b, "%s%.15g..%.15g", key.lo_open ? "above " : "", key.lo, key.hi);
  return b;
}

void set_free_space_key(const FreeSpaceKey& key, double value, FreeSpaceOptions& options) {
  switch (key.type) {
    case KeyType::kNumber:
      options.*(key.number) = static_cast<float>(value * key.scale);
      break;
    case KeyType::kInteger:
      options.*(key.integer) = static_cast<int>(value);
      break;
    case KeyType::kLabel:
      options.*(key.label) = static_cast<std::uint8_t>(value);
      break;
    case KeyType::kFootprint:
    case KeyType::kPath:
      break;  // not a number: each reader fills options.footprint / self_mask_image itself
  }
}

double free_space_key_value(const FreeSpaceKey& key, const FreeSpaceOptions& options) {
  switch (key.type) {
    case KeyType::kNumber:
      return static_cast<double>(options.*(key.number)) / key.scale;
    case KeyType::kInteger:
      return options.*(key.integer);
    case KeyType::kLabel:
      return options.*(key.label);
    case KeyType::kFootprint:
      return options.footprint.count;
    case KeyType::kPath:
      return static_cast<double>(options.self_mask_image.size());
  }
  return 0.0;
}

}  // namespace panonav::nav
