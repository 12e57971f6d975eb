// SPDX-License-Identifier: Apache-2.0
#include "nav/polar_plot.hpp"

#include <cmath>
#include <cstring>
#include <numbers>

namespace panonav::nav {

Status draw_polar_plot(const SectorScan& scan, float max_range_m, vision::MutableImageView out) {
  if (out.data == nullptr || out.width != out.height || out.width < 16 ||
      out.row_stride < static_cast<std::size_t>(out.width) * 3) {
    return invalid_argument("polar plot: the image must be square, at least 16x16");
  }
  if (scan.count < 1 || scan.count > kMaxSectors || !(scan.angle_increment_rad > 0.0f)) {
    return invalid_argument("polar plot: the scan has no sectors");
  }
  if (!(max_range_m > 0.0f) || !std::isfinite(max_range_m)) {
    return invalid_argument("polar plot: max range must be a positive number");
  }
  const double half = out.width / 2.0;
  const double metres_per_px = max_range_m / half;
  const double rim_m = 2.0 * metres_per_px;
  const double inc = scan.angle_increment_rad;
  for (int row = 0; row < out.height; ++row) {
    std::uint8_t* px = out.row(row);
    for (int col = 0; col < out.width; ++col, px += 3) {
      // Image up is the robot's +x, image left its +y.
      const double x = (half - (row + 0.5)) * metres_per_px;
      const double y = (half - (col + 0.5)) * metres_per_px;
      const double r = std::hypot(x, y);
      const std::uint8_t* c = PlotColours::kBackground;
      if (r <= max_range_m) {
        int s = static_cast<int>(std::lround(std::atan2(y, x) / inc)) % scan.count;
        if (s < 0) s += scan.count;
        const Sector& sec = scan.sectors[static_cast<std::size_t>(s)];
        if (sec.state == SectorState::kUnknown) {
          c = PlotColours::kUnknown;
        } else if (r <= sec.range_m) {
          const bool rim = sec.state == SectorState::kObstacle && r > sec.range_m - rim_m;
          c = sec.state == SectorState::kFree ? PlotColours::kFree
              : rim                           ? PlotColours::kObstacleRim
                                              : PlotColours::kObstacle;
        }
        // One-pixel rings at whole metres, drawn over everything so distances can be read off.
        if (std::fabs(r - std::round(r)) < 0.5 * metres_per_px && std::round(r) >= 1.0) {
          c = PlotColours::kRing;
        }
      }
      std::memcpy(px, c, 3);
    }
  }
  return Status::ok();
}

}  // namespace panonav::nav
