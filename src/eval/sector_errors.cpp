// SPDX-License-Identifier: Apache-2.0
#include "eval/sector_errors.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <string>

namespace panonav::eval {

double sector_range_m(const Sector& s, double max_range_m, double unknown_m) {
  switch (s.state) {
    case SectorState::kFree:
      return max_range_m;
    case SectorState::kObstacle:
      return std::min(static_cast<double>(s.range_m), max_range_m);
    case SectorState::kUnknown:
      break;
  }
  return unknown_m;
}

Result<SectorErrors> SectorErrors::create(std::size_t capacity) {
  SectorErrors e;
  e.errors_.assign(capacity, 0.0);
  return e;
}

Status SectorErrors::add(const SectorScan& pred, const SectorScan& truth, double max_range_m) {
  if (pred.count != truth.count || pred.count < 0 || pred.count > kMaxSectors) {
    return invalid_argument("sector counts differ: prediction " + std::to_string(pred.count) +
                            ", ground truth " + std::to_string(truth.count));
  }
  if (!(max_range_m > 0) || !std::isfinite(max_range_m)) {
    return invalid_argument("max range must be finite and > 0, got " + std::to_string(max_range_m));
  }
  std::size_t known = 0;
  for (int i = 0; i < truth.count; ++i) {
    if (truth.sectors[static_cast<std::size_t>(i)].state != SectorState::kUnknown) ++known;
  }
  if (known > errors_.size() - size_) {
    return resource_exhausted("sector error storage holds " + std::to_string(errors_.size()) +
                              " errors; " + std::to_string(size_ + known) + " needed");
  }
  for (int i = 0; i < truth.count; ++i) {
    const Sector& t = truth.sectors[static_cast<std::size_t>(i)];
    if (t.state == SectorState::kUnknown) continue;
    const Sector& p = pred.sectors[static_cast<std::size_t>(i)];
    const double rp = sector_range_m(p, max_range_m, 0.0);
    const double rg = sector_range_m(t, max_range_m, 0.0);
    const double err = std::abs(rp - rg);
    errors_[size_++] = err;
    sum_ += err;
    // The exact expressions of tools/fredsnet/metrics.py, so that ranges near a boundary fall on
    // the same side in both.
    if (rp > rg + kSectorOverrunMarginM) ++overruns_;
    if (rp < kSectorPhantomRatio * rg) ++phantoms_;
    if (p.state == SectorState::kUnknown) ++unknowns_;
  }
  return Status::ok();
}

SectorMetrics SectorErrors::result() {
  SectorMetrics m;
  m.count = size_;
  if (size_ == 0) {
    m.median_m = m.mean_m = std::numeric_limits<double>::quiet_NaN();
    m.overrun_fraction = m.phantom_fraction = m.unknown_fraction = m.median_m;
    return m;
  }
  const auto first = errors_.begin();
  const auto last = first + static_cast<std::ptrdiff_t>(size_);
  const auto mid = first + static_cast<std::ptrdiff_t>(size_ / 2);
  std::nth_element(first, mid, last);
  m.median_m = *mid;
  if (size_ % 2 == 0) {
    // The lower middle is the largest of the half before mid.
    m.median_m = 0.5 * (*std::max_element(first, mid) + *mid);
  }
  const auto n = static_cast<double>(size_);
  m.mean_m = sum_ / n;
  m.overrun_fraction = static_cast<double>(overruns_) / n;
  m.phantom_fraction = static_cast<double>(phantoms_) / n;
  m.unknown_fraction = static_cast<double>(unknowns_) / n;
  return m;
}

}  // namespace panonav::eval
