// SPDX-License-Identifier: Apache-2.0
#include "nav/free_space.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <new>
#include <numbers>
#include <string>

#include "nav/footprint.hpp"

namespace panonav::nav {
namespace {

constexpr double kPi = std::numbers::pi;

struct Mat3 {
  double m[3][3];
};

Mat3 mul(const Mat3& a, const Mat3& b) {
  Mat3 r{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      for (int k = 0; k < 3; ++k) r.m[i][j] += a.m[i][k] * b.m[k][j];
    }
  }
  return r;
}

Mat3 camera_to_robot(const FreeSpaceOptions& o) {
  const double cr = std::cos(o.roll_rad), sr = std::sin(o.roll_rad);
  const double cp = std::cos(o.pitch_rad), sp = std::sin(o.pitch_rad);
  const double cy = std::cos(o.yaw_rad), sy = std::sin(o.yaw_rad);
  const Mat3 rx{{{1, 0, 0}, {0, cr, -sr}, {0, sr, cr}}};
  const Mat3 ry{{{cp, 0, sp}, {0, 1, 0}, {-sp, 0, cp}}};
  const Mat3 rz{{{cy, -sy, 0}, {sy, cy, 0}, {0, 0, 1}}};
  return mul(rz, mul(ry, rx));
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

std::string size_text(int w, int h) {
  return std::to_string(w) + "x" + std::to_string(h);
}

}  // namespace

Result<FreeSpace> FreeSpace::create(const FreeSpaceOptions& options, int width, int height) {
  PANONAV_RETURN_IF_ERROR(validate(options));
  // Two pixels per axis is the least that still has a left/right and an up/down.
  if (width < 2 || height < 2 || width > 16384 || height > 8192) {
    return invalid_argument("free space: map size " + size_text(width, height) +
                            " is outside 2x2..16384x8192");
  }
  FreeSpace fs;
  fs.options_ = options;
  fs.width_ = width;
  fs.height_ = height;
  fs.has_offset_ = options.offset_x_m != 0.0f || options.offset_y_m != 0.0f;
  const double increment = 2.0 * kPi / options.sectors;
  fs.inv_increment_ = static_cast<float>(1.0 / increment);

  const auto n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  // The one place that allocates; running out of memory is reported, not thrown.
  try {
    fs.ray_x_.resize(n);
    fs.ray_y_.resize(n);
    fs.ray_z_.resize(n);
    fs.ray_h_.resize(n);
    fs.ray_sector_.resize(n);
    fs.tag_.resize(n);
    fs.range_.resize(n);
    fs.sorted_.resize(n);
    fs.bucket_count_.resize(2 * static_cast<std::size_t>(options.sectors));
    fs.bucket_pos_.resize(fs.bucket_count_.size());
    fs.valid_count_.resize(static_cast<std::size_t>(options.sectors));
    fs.edge_cos_.resize(static_cast<std::size_t>(options.sectors) + 1);
    fs.edge_sin_.resize(fs.edge_cos_.size());
    fs.footprint_extent_.assign(static_cast<std::size_t>(options.sectors), 0.0f);
  } catch (const std::bad_alloc&) {
    return resource_exhausted("free space: no memory for the tables of a " +
                              size_text(width, height) + " map");
  }

  // Edge i is the lower (clockwise) edge of sector i; edge n repeats edge 0.
  for (int i = 0; i <= options.sectors; ++i) {
    const double a = (i % options.sectors - 0.5) * increment;
    fs.edge_cos_[static_cast<std::size_t>(i)] = static_cast<float>(std::cos(a));
    fs.edge_sin_[static_cast<std::size_t>(i)] = static_cast<float>(std::sin(a));
  }

  for (int i = 0; i < options.sectors; ++i) {
    fs.footprint_extent_[static_cast<std::size_t>(i)] =
        footprint_extent(options.footprint, (i - 0.5) * increment, (i + 0.5) * increment);
  }

  const Mat3 r = camera_to_robot(options);
  for (int v = 0; v < height; ++v) {
    // Row 0 looks up; pixel centres sit half a pixel in from the poles.
    const double el = kPi / 2 - kPi * (v + 0.5) / height;
    for (int u = 0; u < width; ++u) {
      // The image centre looks forward and azimuth grows to the left (counter-clockwise seen
      // from above), so the left edge is behind-left and the right edge behind-right.
      const double az = kPi * (1.0 - 2.0 * (u + 0.5) / width);
      const double c[3] = {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
      double d[3];
      for (int i = 0; i < 3; ++i) d[i] = r.m[i][0] * c[0] + r.m[i][1] * c[1] + r.m[i][2] * c[2];
      const std::size_t p = static_cast<std::size_t>(v) * width + u;
      fs.ray_x_[p] = static_cast<float>(d[0]);
      fs.ray_y_[p] = static_cast<float>(d[1]);
      fs.ray_z_[p] = static_cast<float>(d[2]);
      fs.ray_h_[p] = static_cast<float>(std::hypot(d[0], d[1]));
      const double s = std::floor(std::atan2(d[1], d[0]) / increment + 0.5);
      const int sector = static_cast<int>(s) % options.sectors;
      fs.ray_sector_[p] =
          static_cast<std::uint16_t>(sector < 0 ? sector + options.sectors : sector);
    }
  }
  return fs;
}

Status FreeSpace::compute(vision::DepthView depth, vision::LabelView labels, SectorScan& out) {
  if (width_ == 0) return failed_precondition("free space: compute() before create()");
  if (depth.data == nullptr || labels.data == nullptr) {
    return invalid_argument("free space: depth or label view has no data");
  }
  if (depth.width != width_ || depth.height != height_) {
    return invalid_argument("free space: depth map is " + size_text(depth.width, depth.height) +
                            ", expected " + size_text(width_, height_));
  }
  if (labels.width != width_ || labels.height != height_) {
    return invalid_argument("free space: label map is " + size_text(labels.width, labels.height) +
                            ", expected " + size_text(width_, height_));
  }
  if (depth.row_stride < static_cast<std::size_t>(width_) ||
      labels.row_stride < static_cast<std::size_t>(width_)) {
    return invalid_argument("free space: a row stride is smaller than the width");
  }

  const FreeSpaceOptions& o = options_;
  const int n_sectors = o.sectors;
  std::fill(bucket_count_.begin(), bucket_count_.end(), 0);
  std::fill(valid_count_.begin(), valid_count_.end(), 0);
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
  const float* ec = edge_cos_.data();
  const float* es = edge_sin_.data();
  std::uint16_t* tag = tag_.data();
  float* rng = range_.data();
  int* counts = bucket_count_.data();
  int* valid = valid_count_.data();
  const int w = width_;
  const int h = height_;

  for (int v = 0; v < h; ++v) {
    const float* drow = depth.row(v);
    const std::uint8_t* lrow = labels.row(v);
    const std::size_t base = static_cast<std::size_t>(v) * static_cast<std::size_t>(w);
    for (int u = 0; u < w; ++u) {
      const std::size_t p = base + static_cast<std::size_t>(u);
      tag[p] = kNoBucket;
      const float d = drow[u];
      // Written so that NaN fails too.
      if (!(d > 0.0f && d < std::numeric_limits<float>::infinity())) continue;
      ++valid[rs[p]];
      const std::uint8_t label = lrow[u];
      if (label == ceiling_label) continue;
      const float z = tz + d * rz[p];
      if (z > robot_h) continue;
      int kind;  // 0 obstacle, 1 floor
      const float tol_p = tol + depth_err * d * std::fabs(rz[p]);
      if (label == floor_label) {
        kind = std::fabs(z) <= tol_p ? 1 : 0;
      } else if (z >= min_h || z < -tol_p) {
        kind = 0;
      } else {
        continue;
      }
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
      if (kind == 0 && range > max_r) continue;
      const int bucket = 2 * sector + kind;
      tag[p] = static_cast<std::uint16_t>(bucket);
      rng[p] = range;
      ++counts[bucket];
    }
  }

  int pos = 0;
  for (std::size_t b = 0; b < bucket_count_.size(); ++b) {
    bucket_pos_[b] = pos;
    pos += bucket_count_[b];
  }
  const std::size_t n = tag_.size();
  for (std::size_t p = 0; p < n; ++p) {
    if (tag_[p] != kNoBucket) sorted_[bucket_pos_[tag_[p]]++] = range_[p];
  }

  const float frac = o.percentile / 100.0f;
  out.count = n_sectors;
  out.angle_increment_rad = 1.0f / inv_increment_;
  int start = 0;
  for (int s = 0; s < n_sectors; ++s) {
    const int n_obs = bucket_count_[2 * s];
    const int n_floor = bucket_count_[2 * s + 1];
    float* obs = sorted_.data() + start;
    float* flo = obs + n_obs;
    start += n_obs + n_floor;
    Sector& sec = out.sectors[static_cast<std::size_t>(s)];
    sec = Sector{};
    if (valid_count_[s] < o.min_valid_pixels) continue;
    if (n_obs >= o.min_obstacle_pixels) {
      const int k = static_cast<int>(frac * static_cast<float>(n_obs - 1));
      std::nth_element(obs, obs + k, obs + n_obs);
      sec.range_m = obs[k];
      sec.state = SectorState::kObstacle;
    } else if (n_floor >= o.min_floor_pixels) {
      // Floor pixels thin out with the square of range, so a percentile of them would sit far
      // short of the farthest floor; the min_floor_pixels-th farthest rejects stray far labels.
      const int k = n_floor - o.min_floor_pixels;
      std::nth_element(flo, flo + k, flo + n_floor);
      sec.range_m = std::min(flo[k], o.max_range_m);
      sec.state = SectorState::kFree;
    }
  }
  if (o.footprint.count > 0) {
    for (int s = 0; s < n_sectors; ++s) {
      Sector& sec = out.sectors[static_cast<std::size_t>(s)];
      if (sec.state == SectorState::kUnknown) continue;
      sec.range_m = std::max(0.0f, sec.range_m - footprint_extent_[static_cast<std::size_t>(s)]);
    }
  }
  if (o.temporal_alpha < 1.0f) {
    apply_temporal_filter(o.temporal_alpha, previous_, out);
    previous_.count = out.count;
    previous_.angle_increment_rad = out.angle_increment_rad;
    previous_.sectors = out.sectors;
  }
  return Status::ok();
}

}  // namespace panonav::nav
