// SPDX-License-Identifier: Apache-2.0
#include "nav/floor_boundary.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <new>
#include <numbers>

namespace panonav::nav {

Result<FloorBoundary> FloorBoundary::create(int width, int height, int sectors) {
  FloorBoundary b;
  b.width_ = width;
  b.height_ = height;
  const auto w = static_cast<std::size_t>(width);
  try {
    for (auto* v : {&b.start_, &b.top_, &b.resume_, &b.gap_, &b.sector_, &b.order_}) v->resize(w);
    b.state_.resize(w);
    b.nonflat_.resize(w);
    b.open_.resize(w);
    b.last_.resize(w);
    b.next_.resize(w);
    b.sector_count_.resize(static_cast<std::size_t>(sectors));
    b.sector_pos_.resize(static_cast<std::size_t>(sectors));
  } catch (const std::bad_alloc&) {
    return resource_exhausted("free space: no memory for the floor-boundary tables");
  }
  return b;
}

void FloorBoundary::set_start_rows(const RayTables& t) {
  for (int u = 0; u < width_; ++u) {
    int start = -1;
    // Up from the nadir past the body; a column whose ground view is all body has no start.
    for (int v = height_ - 1; v >= 0; --v) {
      const std::size_t p = static_cast<std::size_t>(v) * width_ + u;
      if (t.z[p] >= 0.0f) break;
      if (t.body[p] == 0) {
        start = v;
        break;
      }
    }
    start_[static_cast<std::size_t>(u)] = start;
  }
}

template <bool kFlat>
void FloorBoundary::walk(const RayTables& t, vision::LabelView labels, std::uint8_t floor_label,
                         int gap_px, const FlatTest* flat) {
  int walking = 0;
  int v_max = -1;
  for (int u = 0; u < width_; ++u) {
    if (state_[static_cast<std::size_t>(u)] != kWalking) continue;
    ++walking;
    v_max = std::max(v_max, resume_[static_cast<std::size_t>(u)]);
  }
  // Row by row over all columns at once, so the tables and maps are read in memory order.
  for (int v = v_max; v >= 0 && walking > 0; --v) {
    const std::uint8_t* lrow = labels.row(v);
    const float* drow = kFlat ? flat->depth.row(v) : nullptr;
    const std::size_t base = static_cast<std::size_t>(v) * static_cast<std::size_t>(width_);
    for (int u = 0; u < width_; ++u) {
      const auto c = static_cast<std::size_t>(u);
      if (state_[c] != kWalking || v > resume_[c]) continue;
      const std::size_t p = base + c;
      if (t.z[p] >= 0.0f) {
        // The horizon: floor (or a short gap) all the way means floor beyond any range.
        state_[c] = top_[c] <= start_[c] && gap_[c] <= gap_px ? kOpen : kEnded;
        --walking;
        continue;
      }
      // The robot's body neither extends nor ends the run: a bumper seen between the floor at
      // the nadir and the floor beyond it hides only ground the robot itself stands over.
      if (t.body[p] != 0) continue;
      if (lrow[u] == floor_label) {
        top_[c] = v;
        gap_[c] = 0;
        nonflat_[c] = 0;
        continue;
      }
      ++gap_[c];
      bool stop = gap_[c] > gap_px;
      if constexpr (kFlat) {
        const float d = drow[u] * flat->scale;
        const bool valid = d > 0.0f && d < std::numeric_limits<float>::infinity();
        const float z = t.camera_z + d * t.z[p];
        const float tol = flat->tolerance_m + flat->depth_error_fraction * d * -t.z[p];
        if (!valid || std::fabs(z) > tol) nonflat_[c] = 1;
        stop = gap_[c] > flat->bridge_px || (stop && nonflat_[c] != 0);
      }
      if (stop) {
        state_[c] = kEnded;
        --walking;
      }
    }
  }
  for (int u = 0; u < width_; ++u) {
    const auto c = static_cast<std::size_t>(u);
    // A column that never met the horizon (the walk left the image at its top).
    if (state_[c] == kWalking) state_[c] = top_[c] <= start_[c] ? kOpen : kEnded;
  }
}

void FloorBoundary::walk_labels(const RayTables& t, vision::LabelView labels,
                                std::uint8_t floor_label, int gap_px) {
  for (int u = 0; u < width_; ++u) {
    const auto c = static_cast<std::size_t>(u);
    resume_[c] = start_[c];
    top_[c] = start_[c] + 1;  // empty run
    gap_[c] = 0;
    nonflat_[c] = 0;
    state_[c] = start_[c] >= 0 ? kWalking : kNoView;
  }
  walk<false>(t, labels, floor_label, gap_px, nullptr);
}

void FloorBoundary::extend_flat(const RayTables& t, vision::LabelView labels,
                                std::uint8_t floor_label, int gap_px, const FlatTest& flat) {
  if (flat.bridge_px <= gap_px) return;
  for (int u = 0; u < width_; ++u) {
    const auto c = static_cast<std::size_t>(u);
    if (state_[c] != kEnded) continue;
    resume_[c] = std::min(top_[c], start_[c] + 1) - 1;
    gap_[c] = 0;
    nonflat_[c] = 0;
    state_[c] = kWalking;
  }
  walk<true>(t, labels, floor_label, gap_px, &flat);
}

void FloorBoundary::sector_evidence(const RayTables& t, float percentile, int sectors,
                                    BoundaryEvidence* out) {
  const double increment = 2.0 * std::numbers::pi / sectors;
  std::fill(sector_count_.begin(), sector_count_.end(), 0);
  auto ground_range = [&](std::size_t p, float& x, float& y) {
    const float s = t.camera_z / -t.z[p];
    x = t.camera_x + s * t.x[p];
    y = t.camera_y + s * t.y[p];
    return std::sqrt(x * x + y * y);
  };
  for (int u = 0; u < width_; ++u) {
    const auto c = static_cast<std::size_t>(u);
    sector_[c] = -1;
    // A column without a single floor pixel above the body says nothing: labels that failed
    // (a dark carpet) and an obstacle touching the robot look alike, and depth tells them apart.
    if (state_[c] == kNoView || top_[c] > start_[c]) continue;
    const int row = top_[c];
    const std::size_t p = static_cast<std::size_t>(row) * width_ + c;
    float x, y, nx, ny;
    last_[c] = ground_range(p, x, y);
    next_[c] = row > 0 && t.z[p - width_] < 0.0f ? ground_range(p - width_, nx, ny)
                                                 : std::numeric_limits<float>::infinity();
    open_[c] = state_[c] == kOpen ? 1 : 0;
    // Once per column, so the exact arctangent is affordable.
    const int s = static_cast<int>(std::floor(std::atan2(y, x) / increment + 0.5));
    sector_[c] = ((s % sectors) + sectors) % sectors;
    ++sector_count_[static_cast<std::size_t>(sector_[c])];
  }
  int pos = 0;
  for (int s = 0; s < sectors; ++s) {
    sector_pos_[static_cast<std::size_t>(s)] = pos;
    pos += sector_count_[static_cast<std::size_t>(s)];
  }
  for (int u = 0; u < width_; ++u) {
    const int s = sector_[static_cast<std::size_t>(u)];
    if (s >= 0) order_[static_cast<std::size_t>(sector_pos_[static_cast<std::size_t>(s)]++)] = u;
  }
  const float frac = percentile / 100.0f;
  int begin = 0;
  for (int s = 0; s < sectors; ++s) {
    const int n = sector_count_[static_cast<std::size_t>(s)];
    BoundaryEvidence& e = out[s];
    e = BoundaryEvidence{};
    e.columns = n;
    if (n > 0) {
      int* first = order_.data() + begin;
      const int k = static_cast<int>(frac * static_cast<float>(n - 1));
      std::nth_element(first, first + k, first + n, [&](int a, int b) {
        return last_[static_cast<std::size_t>(a)] < last_[static_cast<std::size_t>(b)];
      });
      const auto c = static_cast<std::size_t>(first[k]);
      e.last_m = last_[c];
      e.next_m = next_[c];
      e.open = open_[c] != 0;
    }
    begin += n;
  }
}

}  // namespace panonav::nav
