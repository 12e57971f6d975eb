// SPDX-License-Identifier: Apache-2.0
// What FreeSpace needs to know about the robot and the camera, with defaults for a small indoor
// robot. Frames and conventions are defined in docs/SECTORS.md.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "panonav/status.hpp"
#include "vision/image.hpp"

namespace panonav::nav {

// The robot's outline seen from above, in the robot frame (metres), counter-clockwise or
// clockwise; it must contain the robot's centre and be star-shaped about it.
struct Footprint {
  static constexpr int kMaxVertices = 16;
  int count = 0;  // 0: no footprint
  std::array<std::array<float, 2>, kMaxVertices> xy{};
};

struct FreeSpaceOptions {
  int sectors = 72;  // N: sector i is centred on 360 * i / N degrees (REP 103, counter-clockwise)

  // The camera in the robot frame (x forward, y left, z up, origin on the floor under the
  // robot's centre). The camera-to-robot rotation is Rz(yaw) * Ry(pitch) * Rx(roll).
  float mount_height_m = 0.5f;
  float roll_rad = 0.0f;
  float pitch_rad = 0.0f;  // positive tips the camera's forward axis down (right-hand about y)
  float yaw_rad = 0.0f;
  float offset_x_m = 0.0f;
  float offset_y_m = 0.0f;

  float min_obstacle_height_m = 0.05f;  // lower non-floor points are the floor's own clutter
  float robot_height_m = 1.0f;          // higher points cannot be hit
  float floor_tolerance_m = 0.05f;      // floor-labelled points further off z = 0 are obstacles
  // The depth's expected relative error. A depth error e*d moves a point along its ray, so its
  // height by e*d*|sin(elevation)|: the floor tolerance grows by that much per pixel. Without
  // it, learned depth a few per cent off turns the floor under the robot (where rays are
  // steep) into obstacles centimetres away. 0 treats depth as exact.
  float depth_error_fraction = 0.2f;
  float max_range_m = 10.0f;    // free distances are capped here; obstacles beyond ignored
  float percentile = 5.0f;      // in percent, 0..50: the low percentile of obstacle ranges
  int min_valid_pixels = 20;    // fewer pixels with usable depth: unknown
  int min_obstacle_pixels = 3;  // fewer obstacle points are speckle
  int min_floor_pixels = 3;     // fewer floor points: no evidence of free space; also the free
                                // distance is the min_floor_pixels-th farthest floor point

  // Across frames: a growing range moves this fraction of the way per frame (shrinking ranges
  // and unknown are taken at once); 1 turns the filter off.
  float temporal_alpha = 1.0f;

  // With a footprint, each known sector reports clearance (its range less the footprint's
  // farthest extent within the sector, at least 0) instead of range from the centre.
  Footprint footprint;

  // --- Floor-boundary ranging (docs/SECTORS.md, "Floor boundary") ---
  // Non-floor pixels the upward walk of a column crosses unconditionally (mislabelled speckle).
  int boundary_gap_px = 2;
  // Longer non-floor gaps, up to this many pixels, are crossed only where the scaled depth puts
  // every pixel of the gap on the floor plane (a rug, a mislabelled patch) and floor resumes.
  int boundary_bridge_px = 12;
  float boundary_percentile = 10.0f;  // 0..50, over the sector's columns' boundary ranges
  // Both supported and boundary / depth obstacle ranges further apart than this factor: they
  // disagree: the sector is an obstacle at the nearer of the two, or unknown when they are
  // more than unknown_ratio apart (>= disagreement_ratio; equal: every disagreement unknown).
  float disagreement_ratio = 1.5f;
  float unknown_ratio = 4.0f;

  // --- Depth scale from the floor ---
  // The per-frame scale fit is clamped to [min, max]; min = max = 1 turns the fit off.
  float depth_scale_min = 0.25f;
  float depth_scale_max = 4.0f;
  // Across frames the log scale moves this fraction of the way to each frame's fit; 1: none.
  float depth_scale_alpha = 0.3f;
  int depth_scale_min_pixels = 200;  // fewer confident floor samples: keep the previous scale
  // Confident floor pixels lie at least this far below the horizon: near it the floor's exact
  // depth grows without bound and a small tilt error changes it by any factor.
  float scale_horizon_margin_rad = 0.087266f;  // 5 degrees

  // --- The robot's own body ---
  // An 8-bit image at the map size, non-zero = body; copied at create(), so the bytes need only
  // live until then. Empty (data == nullptr): no mask image.
  vision::GrayView self_mask{};
  // A mask image file (config key self_mask_image), as given (relative to the working
  // directory). FreeSpace reads no files: the program loads it into self_mask
  // (app/self_mask_file.hpp), and create() refuses a path set without the image loaded.
  std::string self_mask_image;
  // Pixels whose ray points more than this below the horizon are body; pi/2: off.
  float self_mask_depression_rad = 1.5707964f;

  // --- Mount self-check ---
  float mount_check_angle_rad = 0.05235988f;  // 3 degrees, on the implied roll and on pitch
  // On the implied camera height; 0 (default) checks roll and pitch only, because the depth
  // scale is fitted to the configured height (set it only for a model whose depth is metric).
  float mount_check_height_m = 0.0f;
  int mount_check_frames = 10;  // consecutive disagreeing frames before mount_suspect

  std::uint8_t floor_label = 9;    // docs/FREDSNET.md class order
  std::uint8_t ceiling_label = 4;  // ignored whatever its height
};

// Names the first option that is out of range.
Status validate(const FreeSpaceOptions& options);

}  // namespace panonav::nav
