// SPDX-License-Identifier: Apache-2.0
// Free-space sectors from one equirectangular depth map and its label map (docs/SECTORS.md):
// per image column the floor connected to the robot is walked up to where it ends, and the
// mount geometry turns that into a range; the depth map's scale is fitted to the floor plane
// the mount predicts, and the scaled depth's obstacle points give a second range; each sector
// fuses the two (free only where the floor is seen and depth does not contradict it).
// Frames and conventions: docs/SECTORS.md; the options as a file: docs/CONFIG.md.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <string_view>

#include "panonav/image.hpp"
#include "panonav/sectors.hpp"
#include "panonav/status.hpp"

namespace panonav {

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
  GrayView self_mask{};
  // A mask image file (config key self_mask_image), as given (relative to the working
  // directory). FreeSpace reads no files: the program loads it into self_mask
  // (`panonav sectors`, `run`, `replay`), and create() refuses a path set without the image
  // loaded.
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

// Names the first option that is out of range (InvalidArgument).
Status validate_free_space_options(const FreeSpaceOptions& options);

// The options as a `key = value` file (the keys of docs/CONFIG.md, angles in degrees): every key
// optional, none repeated, unknown keys refused; errors name the file, line and key. The daemon's
// YAML `sectors:` section takes the same keys.
Result<FreeSpaceOptions> parse_free_space_config(std::string_view text, const std::string& name);
Result<FreeSpaceOptions> read_free_space_config(const std::string& path);

// Which evidence decided a sector (FreeSpaceDiagnostics::source).
enum class SectorSource : std::uint8_t {
  kNoEvidence = 0,  // too few valid depth pixels, or neither kind says anything: unknown
  kBoundary = 1,    // the floor boundary alone (free, or an obstacle depth does not see)
  kDepth = 2,       // the scaled depth alone (no boundary, or it contradicts a free boundary)
  kBoth = 3,        // boundary and depth agree on an obstacle
  kDisagree = 4,    // boundary and depth obstacle ranges too far apart: the nearer, or unknown
};

// "none", "boundary", "depth", "both", "disagree".
const char* sector_source_name(SectorSource source);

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

class FreeSpace {
 public:
  // Builds the look-up tables for width x height maps and copies options.self_mask (which must
  // then be width x height); the only call that allocates.
  static Result<FreeSpace> create(const FreeSpaceOptions& options, int width, int height);
  FreeSpace(FreeSpace&&) noexcept;
  FreeSpace& operator=(FreeSpace&&) noexcept;
  ~FreeSpace();

  // Fills out.count, out.angle_increment_rad and out.sectors[0, count); leaves the timestamp and
  // sequence to the caller, and refreshes diagnostics(). Filters across frames as the options
  // say (temporal_alpha, depth_scale_alpha, the mount check). Maps of another size than
  // create() was given are refused; depth that is NaN, infinite or <= 0 is not evidence of
  // anything. Allocates nothing.
  Status compute(DepthView depth, LabelView labels, SectorScan& out);
  // The last successful compute()'s measurements.
  const FreeSpaceDiagnostics& diagnostics() const;
  // Forgets the previous frames (after a gap in the stream, say).
  void reset_history();
  const FreeSpaceOptions& options() const;

 private:
  struct State;
  explicit FreeSpace(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace panonav
