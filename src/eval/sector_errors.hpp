// SPDX-License-Identifier: Apache-2.0
// Free-space sector error against ground truth (docs/EVAL.md): each sector becomes a range in
// metres (free = the cap, an obstacle its range capped, a predicted unknown 0 m because the
// robot must treat it as blocked), sectors of unknown ground truth are skipped, and the error is
// |r_pred - r_gt|. The median needs every error, so storage for all of them is reserved once.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "panonav/sectors.hpp"
#include "panonav/status.hpp"

namespace panonav::eval {

struct SectorMetrics {
  std::uint64_t count = 0;  // sectors compared
  // NaN when count == 0; the median of an even count is the mean of the middle two.
  double median_m = 0, mean_m = 0;
};

// The range a sector counts as: see the file comment. `unknown_m` is what an unknown sector
// counts as (0 for predictions).
double sector_range_m(const Sector& s, double max_range_m, double unknown_m);

class SectorErrors {
 public:
  // Room for `capacity` errors (frames x sectors); the only allocation.
  static Result<SectorErrors> create(std::size_t capacity);

  // One frame: pred.count must equal truth.count; max_range_m > 0 is the cap that free sectors
  // count as. ResourceExhausted (and nothing added) if the errors would exceed the capacity.
  // Allocates nothing.
  Status add(const SectorScan& pred, const SectorScan& truth, double max_range_m);

  // Reorders the stored errors (nth_element) to find the median; allocates nothing.
  SectorMetrics result();

  std::size_t size() const { return size_; }
  std::size_t capacity() const { return errors_.size(); }

 private:
  std::vector<double> errors_;  // [0, size_) in use
  std::size_t size_ = 0;
  double sum_ = 0;
};

}  // namespace panonav::eval
