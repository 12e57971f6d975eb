// SPDX-License-Identifier: Apache-2.0
// FreeSpace's per-pixel passes: the confident floor samples behind the scale and plane fits,
// and the scaled depth's points classified into obstacle and floor by sector.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "nav/floor_plane.hpp"
#include "nav/free_space.hpp"
#include "nav/mount_geometry.hpp"

namespace panonav::nav {
namespace {

constexpr double kPi = std::numbers::pi;

inline bool usable(float d) {
  return d > 0.0f && d < std::numeric_limits<float>::infinity();  // NaN fails too
}

// atan2 to about 1e-5 rad (a minimax polynomial on [0, 1] with octant folding), for the one and
// two sector scans whose wedges are too wide for the edge walk; std::atan2 per point would cost
// about a millisecond a frame, and 1e-5 rad only moves points lying that close to an edge.
inline float fast_atan2(float y, float x) {
  const float ax = std::fabs(x), ay = std::fabs(y);
  const float hi = std::max(ax, ay);
  if (hi == 0.0f) return 0.0f;
  const float t = std::min(ax, ay) / hi;
  const float t2 = t * t;
  float a =
      t *
      (0.99997726f +
       t2 * (-0.33262347f +
             t2 * (0.19354346f + t2 * (-0.11643287f + t2 * (0.05265332f + t2 * -0.01172120f)))));
  if (ay > ax) a = static_cast<float>(kPi / 2) - a;
  if (x < 0.0f) a = static_cast<float>(kPi) - a;
  return y < 0.0f ? -a : a;
}

}  // namespace

int FreeSpace::collect_floor_samples(vision::DepthView depth, vision::LabelView labels) {
  const float tz = options_.mount_height_m;
  const float below = -std::sin(options_.scale_horizon_margin_rad);
  const std::uint8_t floor_label = options_.floor_label;
  int n = 0;
  for (int v = sample_step_ / 2; v < height_; v += sample_step_) {
    const float* drow = depth.row(v);
    const std::uint8_t* lrow = labels.row(v);
    const std::size_t base = static_cast<std::size_t>(v) * static_cast<std::size_t>(width_);
    for (int u = sample_step_ / 2; u < width_; u += sample_step_) {
      // Only the run connected to the robot: a floor label beyond a wall is not evidence.
      if (v > boundary_.start_row(u) || v < boundary_.top_row(u)) continue;
      const std::size_t p = base + static_cast<std::size_t>(u);
      const float d = drow[u];
      if (lrow[u] != floor_label || body_[p] != 0 || ray_z_[p] >= below || !usable(d)) continue;
      sample_ratio_[static_cast<std::size_t>(n)] = tz / (-ray_z_[p] * d);
      sample_pixel_[static_cast<std::size_t>(n)] = static_cast<std::uint32_t>(p);
      ++n;
    }
  }
  return n;
}

void FreeSpace::check_mount(vision::DepthView depth, float scale, int samples) {
  const FreeSpaceOptions& o = options_;
  MountHealth& m = diag_.mount;
  const Eigen::Vector3f camera(o.offset_x_m, o.offset_y_m, o.mount_height_m);
  for (int i = 0; i < samples; ++i) {
    const std::size_t p = sample_pixel_[static_cast<std::size_t>(i)];
    const float d = scale * depth.row(static_cast<int>(p / width_))[p % width_];
    Eigen::Map<Eigen::Vector3f>(sample_point_.data() + 3 * static_cast<std::size_t>(i)) =
        camera + d * Eigen::Vector3f(ray_x_[p], ray_y_[p], ray_z_[p]);
    // The same allowance as for floor points: depth error moves a point in height.
    sample_tol_[static_cast<std::size_t>(i)] =
        std::max(o.floor_tolerance_m + o.depth_error_fraction * d * -ray_z_[p], 1e-3f);
  }
  const PlaneFit plane =
      samples >= o.depth_scale_min_pixels
          ? fit_floor_plane(sample_point_.data(), sample_tol_.data(), samples, camera)
          : PlaneFit{};
  m.fitted = plane.ok;
  m.points = plane.ok ? samples : 0;
  if (!plane.ok) {
    // No evidence either way: the count neither grows nor resets.
    m.height_m = m.roll_rad = m.pitch_rad = m.plane_rms_m = kNoValue;
    m.disagrees = false;
  } else {
    const ImpliedTilt tilt =
        implied_tilt(Eigen::Map<const Eigen::Matrix3f>(rotation_.data()), plane.normal);
    m.roll_rad = tilt.roll_rad;
    m.pitch_rad = tilt.pitch_rad;
    // The points were scaled to the configured height; unscaled, they give the model's own.
    m.height_m = plane.camera_height_m / scale;
    m.plane_rms_m = plane.rms_m;
    auto angle_off = [](float a, float b) {
      return std::fabs(std::remainder(a - b, static_cast<float>(2 * kPi)));
    };
    m.disagrees = angle_off(tilt.roll_rad, o.roll_rad) > o.mount_check_angle_rad ||
                  angle_off(tilt.pitch_rad, o.pitch_rad) > o.mount_check_angle_rad ||
                  (o.mount_check_height_m > 0.0f &&
                   std::fabs(m.height_m - o.mount_height_m) > o.mount_check_height_m);
    suspect_frames_ = m.disagrees ? suspect_frames_ + 1 : 0;
  }
  m.suspect_frames = suspect_frames_;
  m.mount_suspect = suspect_frames_ >= o.mount_check_frames;
}

void FreeSpace::classify_points(vision::DepthView depth, vision::LabelView labels, float scale) {
  const FreeSpaceOptions& o = options_;
  const int n_sectors = o.sectors;
  std::fill(bucket_count_.begin(), bucket_count_.end(), 0);
  std::fill(valid_count_.begin(), valid_count_.end(), 0);
  std::fill(floor_count_.begin(), floor_count_.end(), 0);
  // Everything the loop reads lives in locals: the counter increments are int stores, which
  // the compiler must otherwise assume may change any int member and so reload them all.
  const float tz = o.mount_height_m;
  const float tx = o.offset_x_m;
  const float ty = o.offset_y_m;
  const float robot_h = o.robot_height_m;
  const float min_h = o.min_obstacle_height_m;
  const float tol = o.floor_tolerance_m;
  const float depth_err = o.depth_error_fraction;
  const float max_r = o.max_range_m;
  const std::uint8_t floor_label = o.floor_label;
  const std::uint8_t ceiling_label = o.ceiling_label;
  const bool offset = has_offset_;
  const bool walk = n_sectors >= 3;
  const float inv_inc = inv_increment_;
  const auto fn_sectors = static_cast<float>(n_sectors);
  const float* rx = ray_x_.data();
  const float* ry = ray_y_.data();
  const float* rz = ray_z_.data();
  const float* rh = ray_h_.data();
  const std::uint16_t* rs = ray_sector_.data();
  const std::uint8_t* body = body_.data();
  const float* ec = edge_cos_.data();
  const float* es = edge_sin_.data();
  std::uint16_t* tag = tag_.data();
  float* rng = range_.data();
  int* counts = bucket_count_.data();
  int* valid = valid_count_.data();
  int* floors = floor_count_.data();
  const int w = width_;
  const int h = height_;

  for (int v = 0; v < h; ++v) {
    const float* drow = depth.row(v);
    const std::uint8_t* lrow = labels.row(v);
    const std::size_t base = static_cast<std::size_t>(v) * static_cast<std::size_t>(w);
    for (int u = 0; u < w; ++u) {
      const std::size_t p = base + static_cast<std::size_t>(u);
      tag[p] = kNoBucket;
      const float d = drow[u] * scale;
      // The robot's body is not evidence of anything around it.
      if (!usable(d) || body[p] != 0) continue;
      ++valid[rs[p]];
      const std::uint8_t label = lrow[u];
      if (label == ceiling_label) continue;
      const float z = tz + d * rz[p];
      if (z > robot_h) continue;
      const float tol_p = tol + depth_err * d * std::fabs(rz[p]);
      if (label == floor_label && std::fabs(z) <= tol_p) {
        // Only counted: where the floor ends is the boundary's job. By the ray's sector, which
        // for an offset camera may be the neighbour of the point's near an edge; a count
        // needs no more.
        ++floors[rs[p]];
        continue;
      }
      // A floor label off the plane is an obstacle too: a wrong label or a wrong mount must not
      // open space.
      if (label != floor_label && z < min_h && z >= -tol_p) continue;
      float range;
      int sector = rs[p];
      if (!offset) {
        range = d * rh[p];
      } else {
        const float x = tx + d * rx[p];
        const float y = ty + d * ry[p];
        range = std::sqrt(x * x + y * y);
        if (walk) {
          // Sector s holds the point when it is counter-clockwise of (or on) the lower edge and
          // clockwise of the upper one. Wedges under pi end the walk within n steps; the bound
          // keeps a point at the robot's very centre (on every edge) from looping.
          for (int i = 0; i < n_sectors && ec[sector] * y - es[sector] * x < 0.0f; ++i) {
            sector = sector == 0 ? n_sectors - 1 : sector - 1;
          }
          for (int i = 0; i < n_sectors && ec[sector + 1] * y - es[sector + 1] * x >= 0.0f; ++i) {
            sector = sector + 1 == n_sectors ? 0 : sector + 1;
          }
        } else {
          // Shifted positive so truncation is floor: std::floor is a libm call without SSE4.1.
          sector = static_cast<int>(fast_atan2(y, x) * inv_inc + 0.5f + fn_sectors) - n_sectors;
          // The angle is within [-pi, pi], so one wrap suffices (and no integer division).
          if (sector < 0) sector += n_sectors;
          if (sector >= n_sectors) sector -= n_sectors;
        }
      }
      if (range > max_r) continue;
      tag[p] = static_cast<std::uint16_t>(sector);
      rng[p] = range;
      ++counts[sector];
    }
  }

  int pos = 0;
  int* bucket_pos = bucket_pos_.data();
  for (int s = 0; s < n_sectors; ++s) {
    bucket_pos[s] = pos;
    pos += counts[s];
  }
  float* sorted = sorted_.data();
  const std::size_t n = tag_.size();
  for (std::size_t p = 0; p < n; ++p) {
    if (tag[p] != kNoBucket) sorted[bucket_pos[tag[p]]++] = rng[p];
  }
}

}  // namespace panonav::nav
