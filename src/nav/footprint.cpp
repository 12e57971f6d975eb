// SPDX-License-Identifier: Apache-2.0
#include "nav/footprint.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

namespace panonav::nav {
namespace {

// Distance from the origin to the outline along (cos a, sin a): the farthest crossing, which
// for a star-shaped outline is the only one and otherwise errs towards less clearance.
double extent_at(const Footprint& f, double a) {
  const double dx = std::cos(a), dy = std::sin(a);
  double best = 0.0;
  for (int i = 0; i < f.count; ++i) {
    const auto& p = f.xy[static_cast<std::size_t>(i)];
    const auto& q = f.xy[static_cast<std::size_t>((i + 1) % f.count)];
    const double ex = q[0] - p[0], ey = q[1] - p[1];
    const double den = dx * ey - dy * ex;
    if (std::fabs(den) < 1e-12) continue;
    // origin + t d = p + s e
    const double t = (p[0] * ey - p[1] * ex) / den;
    const double s = (p[0] * dy - p[1] * dx) / den;
    if (t > 0.0 && s >= -1e-9 && s <= 1.0 + 1e-9) best = std::max(best, t);
  }
  return best;
}

bool contains_origin(const Footprint& f) {
  bool inside = false;
  for (int i = 0, j = f.count - 1; i < f.count; j = i++) {
    const auto& a = f.xy[static_cast<std::size_t>(i)];
    const auto& b = f.xy[static_cast<std::size_t>(j)];
    if ((a[1] > 0.0f) != (b[1] > 0.0f)) {
      const double x = a[0] + (0.0 - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
      if (x > 0.0) inside = !inside;
    }
  }
  return inside;
}

}  // namespace

Status validate_footprint(const Footprint& f) {
  if (f.count == 0) return Status::ok();
  if (f.count < 3 || f.count > Footprint::kMaxVertices) {
    return invalid_argument("footprint needs 3.." + std::to_string(Footprint::kMaxVertices) +
                            " vertices, got " + std::to_string(f.count));
  }
  for (int i = 0; i < f.count; ++i) {
    const auto& v = f.xy[static_cast<std::size_t>(i)];
    if (!std::isfinite(v[0]) || !std::isfinite(v[1])) {
      return invalid_argument("footprint vertex " + std::to_string(i) + " is not finite");
    }
  }
  if (!contains_origin(f)) return invalid_argument("footprint must contain the robot's centre");
  return Status::ok();
}

float footprint_extent(const Footprint& f, double lo, double hi) {
  if (f.count == 0) return 0.0f;
  constexpr int kSamples = 32;
  double best = 0.0;
  for (int i = 0; i <= kSamples; ++i)
    best = std::max(best, extent_at(f, lo + (hi - lo) * i / kSamples));
  const double two_pi = 2.0 * std::numbers::pi;
  for (int i = 0; i < f.count; ++i) {
    const auto& v = f.xy[static_cast<std::size_t>(i)];
    // The vertex's azimuth moved into [lo, lo + 2 pi).
    double a = std::atan2(v[1], v[0]);
    a = lo + std::fmod(std::fmod(a - lo, two_pi) + two_pi, two_pi);
    if (a <= hi) best = std::max(best, std::hypot(double{v[0]}, double{v[1]}));
  }
  return static_cast<float>(best);
}

}  // namespace panonav::nav
