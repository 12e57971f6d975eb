// SPDX-License-Identifier: Apache-2.0
#include "app/overlay_scale.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "nav/footprint.hpp"

namespace panonav::app {
namespace {

// The k-th value of the 1-2-5 series that starts at `base`: base, 2 base, 5 base, 10 base, ...
double one_two_five(int k, double base) {
  static constexpr double kMantissa[3] = {1.0, 2.0, 5.0};
  const int decade = k / 3;
  return base * kMantissa[k % 3] * std::pow(10.0, decade);
}

// Nearest-rank percentile of an unsorted sample (reorders it).
float percentile(std::vector<float>& v, double p) {
  const auto k =
      static_cast<std::size_t>(std::lround(p / 100.0 * static_cast<double>(v.size() - 1)));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

}  // namespace

double nice_ring_step(double farthest_m) {
  if (!(farthest_m > 0.0) || !std::isfinite(farthest_m)) return 0.5;
  // 0.5 m first (finer rings crowd a plot a person reads across a room), then 1, 2, 5, 10, ...
  for (int k = 0;; ++k) {
    const double step = k == 0 ? 0.5 : one_two_five(k - 1, 1.0);
    if (std::ceil(farthest_m / step - 1e-9) <= kMaxRangeRings) return step;
  }
}

double nice_axis_step(double span, int max_intervals) {
  if (!(span > 0.0) || !std::isfinite(span)) return 1.0;
  for (int k = 0;; ++k) {
    const double step = one_two_five(k, 0.001);
    if (std::ceil(span / step - 1e-9) <= max_intervals) return step;
  }
}

double sector_radius_m(const SectorScan& scan, const Footprint& footprint, int i) {
  const double r = scan.sectors[static_cast<std::size_t>(i)].range_m;
  if (footprint.count == 0) return r;
  const double half = scan.angle_increment_rad / 2.0;
  const double c = scan.centre_angle_rad(i);
  return r + nav::footprint_extent(footprint, c - half, c + half);
}

PolarScale polar_scale(const SectorScan& scan, const Footprint& footprint) {
  double farthest = 0.0;
  for (int i = 0; i < scan.count; ++i) {
    if (scan.sectors[static_cast<std::size_t>(i)].state == SectorState::kUnknown) continue;
    const double r = sector_radius_m(scan, footprint, i);
    if (std::isfinite(r)) farthest = std::max(farthest, r);
  }
  PolarScale s;
  s.ring_step_m = nice_ring_step(farthest);
  s.rings = std::max(1, static_cast<int>(std::ceil(farthest / s.ring_step_m - 1e-9)));
  s.radius_m = s.rings * s.ring_step_m;
  return s;
}

DepthBar depth_bar_range(DepthView depth, float scale) {
  std::vector<float> valid;
  valid.reserve(static_cast<std::size_t>(std::max(0, depth.width)) *
                static_cast<std::size_t>(std::max(0, depth.height)));
  for (int y = 0; y < depth.height && depth.data != nullptr; ++y) {
    const float* row = depth.row(y);
    for (int x = 0; x < depth.width; ++x) {
      const float d = row[x] * scale;
      if (d > 0.0f && std::isfinite(d)) valid.push_back(d);
    }
  }
  DepthBar bar;
  bar.valid_pixels = static_cast<int>(valid.size());
  if (valid.empty()) return bar;
  const double lo = percentile(valid, 2.0);
  const double hi = percentile(valid, 98.0);
  constexpr int kMaxIntervals = 6;
  for (int k = 0;; ++k) {
    const double tick = one_two_five(k, 0.1);
    const double a = std::floor(lo / tick + 1e-9) * tick;
    double b = std::ceil(hi / tick - 1e-9) * tick;
    if (b <= a) b = a + tick;
    if (std::lround((b - a) / tick) <= kMaxIntervals) {
      bar.lo_m = static_cast<float>(a);
      bar.hi_m = static_cast<float>(b);
      bar.tick_m = static_cast<float>(tick);
      return bar;
    }
  }
}

}  // namespace panonav::app
