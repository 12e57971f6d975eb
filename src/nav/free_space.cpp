// SPDX-License-Identifier: Apache-2.0
#include "nav/free_space.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <new>
#include <numbers>
#include <string>

#include "nav/footprint.hpp"
#include "nav/mount_geometry.hpp"

namespace panonav::nav {
namespace {

constexpr double kPi = std::numbers::pi;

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
  if (options.self_mask.data != nullptr &&
      (options.self_mask.width != width || options.self_mask.height != height)) {
    return invalid_argument("free space: self mask is " +
                            size_text(options.self_mask.width, options.self_mask.height) +
                            ", the maps are " + size_text(width, height));
  }
  if (!options.self_mask_image.empty() && options.self_mask.data == nullptr) {
    return invalid_argument("free space: self_mask_image '" + options.self_mask_image +
                            "' is set but not loaded into self_mask (FreeSpace reads no files)");
  }
  FreeSpace fs;
  fs.options_ = options;
  fs.options_.self_mask = {};
  fs.width_ = width;
  fs.height_ = height;
  fs.has_offset_ = options.offset_x_m != 0.0f || options.offset_y_m != 0.0f;
  const double increment = 2.0 * kPi / options.sectors;
  fs.inv_increment_ = static_cast<float>(1.0 / increment);
  // A grid of about 8k pixels of the whole map (some 2-4k of them floor) for the scale and
  // plane fits: plenty for a median and a three-parameter plane, and their cost (a selection
  // and a few weighted passes) stays flat as the map grows.
  fs.sample_step_ =
      std::max(1, static_cast<int>(std::lround(std::sqrt(width * 1.0 * height / 8192.0))));

  const auto n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  const std::size_t samples =
      static_cast<std::size_t>((width + fs.sample_step_ - 1) / fs.sample_step_) *
      static_cast<std::size_t>((height + fs.sample_step_ - 1) / fs.sample_step_);
  auto boundary = FloorBoundary::create(width, height, options.sectors);
  if (!boundary) return boundary.status();
  fs.boundary_ = std::move(boundary).value();
  // The one place that allocates; running out of memory is reported, not thrown.
  try {
    for (auto* t : {&fs.ray_x_, &fs.ray_y_, &fs.ray_z_, &fs.ray_h_, &fs.range_, &fs.sorted_}) {
      t->resize(n);
    }
    fs.ray_sector_.resize(n);
    fs.body_.assign(n, 0);
    fs.tag_.resize(n);
    fs.bucket_count_.resize(static_cast<std::size_t>(options.sectors));
    fs.bucket_pos_.resize(fs.bucket_count_.size());
    fs.valid_count_.resize(static_cast<std::size_t>(options.sectors));
    fs.floor_count_.resize(static_cast<std::size_t>(options.sectors));
    fs.edge_cos_.resize(static_cast<std::size_t>(options.sectors) + 1);
    fs.edge_sin_.resize(fs.edge_cos_.size());
    fs.footprint_extent_.assign(static_cast<std::size_t>(options.sectors), 0.0f);
    fs.sample_ratio_.resize(samples);
    fs.sample_tol_.resize(samples);
    fs.sample_pixel_.resize(samples);
    fs.sample_point_.resize(3 * samples);
    fs.boundary_evidence_.resize(static_cast<std::size_t>(options.sectors));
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

  const Eigen::Matrix3d r = camera_to_robot(options);
  Eigen::Map<Eigen::Matrix3f>(fs.rotation_.data()) = r.cast<float>();
  const double body_below = -std::sin(static_cast<double>(options.self_mask_depression_rad));
  const bool depression_mask = options.self_mask_depression_rad < 1.5707f;
  for (int v = 0; v < height; ++v) {
    const std::uint8_t* mask_row =
        options.self_mask.data != nullptr ? options.self_mask.row(v) : nullptr;
    for (int u = 0; u < width; ++u) {
      const Eigen::Vector3d d = r * equirect_ray(u, v, width, height);
      const std::size_t p = static_cast<std::size_t>(v) * width + u;
      fs.ray_x_[p] = static_cast<float>(d.x());
      fs.ray_y_[p] = static_cast<float>(d.y());
      fs.ray_z_[p] = static_cast<float>(d.z());
      fs.ray_h_[p] = static_cast<float>(d.head<2>().norm());
      const double s = std::floor(std::atan2(d.y(), d.x()) / increment + 0.5);
      const int sector = static_cast<int>(s) % options.sectors;
      fs.ray_sector_[p] =
          static_cast<std::uint16_t>(sector < 0 ? sector + options.sectors : sector);
      const bool body =
          (mask_row != nullptr && mask_row[u] != 0) || (depression_mask && d.z() < body_below);
      fs.body_[p] = body ? 1 : 0;
    }
  }
  fs.boundary_.set_start_rows(fs.ray_tables());
  return fs;
}

RayTables FreeSpace::ray_tables() const {
  RayTables t;
  t.width = width_;
  t.height = height_;
  t.x = ray_x_.data();
  t.y = ray_y_.data();
  t.z = ray_z_.data();
  t.body = body_.data();
  t.camera_x = options_.offset_x_m;
  t.camera_y = options_.offset_y_m;
  t.camera_z = options_.mount_height_m;
  return t;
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
  const RayTables tables = ray_tables();

  // 1. Where the floor connected to the robot ends, from the labels alone.
  boundary_.walk_labels(tables, labels, o.floor_label, o.boundary_gap_px);
  // 2. The depth scale, from the confident floor inside those runs.
  const int samples = collect_floor_samples(depth, labels);
  const ScaleFit fit = fit_depth_scale(sample_ratio_.data(), samples, o.depth_scale_min_pixels);
  const float scale = scale_.update(fit, o.depth_scale_min, o.depth_scale_max, o.depth_scale_alpha);
  diag_.depth_scale = scale;
  diag_.depth_scale_raw = fit.ok ? fit.scale : kNoValue;
  diag_.scale_residual = fit.ok ? fit.residual : kNoValue;
  diag_.scale_pixels = fit.ok ? samples : 0;
  // 3. Runs cut by a gap that the scaled depth puts on the floor plane go on past it.
  FlatTest flat;
  flat.depth = depth;
  flat.scale = scale;
  flat.tolerance_m = o.floor_tolerance_m;
  flat.depth_error_fraction = o.depth_error_fraction;
  flat.bridge_px = o.boundary_bridge_px;
  boundary_.extend_flat(tables, labels, o.floor_label, o.boundary_gap_px, flat);
  boundary_.sector_evidence(tables, o.boundary_percentile, o.sectors, boundary_evidence_.data());
  // 4. The scaled depth's obstacle and floor points, sorted by sector.
  classify_points(depth, labels, scale);
  check_mount(depth, scale, samples);

  // 5. Each sector from both (docs/SECTORS.md, "Fusion").
  const int n_sectors = o.sectors;
  FusionRules rules;
  rules.max_range_m = o.max_range_m;
  rules.disagreement_ratio = o.disagreement_ratio;
  rules.unknown_ratio = o.unknown_ratio;
  rules.min_valid_pixels = o.min_valid_pixels;
  rules.min_obstacle_pixels = o.min_obstacle_pixels;
  rules.min_floor_pixels = o.min_floor_pixels;
  const float frac = o.percentile / 100.0f;
  out.count = n_sectors;
  out.angle_increment_rad = 1.0f / inv_increment_;
  diag_.sectors = n_sectors;
  int start = 0;
  for (int s = 0; s < n_sectors; ++s) {
    const auto si = static_cast<std::size_t>(s);
    DepthEvidence d;
    d.valid_pixels = valid_count_[si];
    d.obstacle_pixels = bucket_count_[si];
    d.floor_pixels = floor_count_[si];
    float* obs = sorted_.data() + start;
    start += d.obstacle_pixels;
    if (d.obstacle_pixels >= o.min_obstacle_pixels) {
      const int k = static_cast<int>(frac * static_cast<float>(d.obstacle_pixels - 1));
      std::nth_element(obs, obs + k, obs + d.obstacle_pixels);
      d.obstacle_m = obs[k];
      // The percentile's selection leaves the k nearest before it, so the m-th nearest is
      // found in that prefix (or is the percentile itself).
      const int m = o.min_obstacle_pixels - 1;
      if (m < k) std::nth_element(obs, obs + m, obs + k);
      d.nearest_m = m <= k ? obs[m] : d.obstacle_m;
    }
    const BoundaryEvidence& b = boundary_evidence_[si];
    const FusedSector f = fuse_sector(b, d, rules);
    out.sectors[si] = f.sector;
    diag_.source[si] = f.source;
    diag_.boundary_m[si] = b.columns == 0 ? kNoValue
                           : b.open       ? std::numeric_limits<float>::infinity()
                                          : b.last_m;
    diag_.depth_obstacle_m[si] =
        d.obstacle_pixels >= o.min_obstacle_pixels ? d.obstacle_m : kNoValue;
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
