// SPDX-License-Identifier: Apache-2.0
// Free-space sector error against ground truth (docs/EVAL.md): each sector becomes a range in
// metres (free = the cap, an obstacle its range capped, a predicted unknown 0 m because the
// robot must treat it as blocked), sectors of unknown ground truth are skipped, and the error is
// |r_pred - r_gt|. The median needs every error, so storage for all of them is reserved once.
// The median hides which way a sector is wrong, and reporting an obstacle farther than it is can
// drive the robot into it, so the overrun, phantom and unknown fractions count that separately.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "panonav/sectors.hpp"
#include "panonav/status.hpp"

namespace panonav::eval {

// A compared sector is an overrun when r_pred > r_gt + kSectorOverrunMarginM (strict, in
// double): reported farther than the truth by more than a margin that absorbs the estimator's
// small biases. 0.3 is not a binary fraction, so no pair of float ranges lies exactly on it.
inline constexpr double kSectorOverrunMarginM = 0.3;
// A compared sector is a phantom when r_pred < kSectorPhantomRatio * r_gt (strict): blocked at
// under half its true range, so the robot stops or detours for nothing. A predicted unknown
// (0 m) is one wherever r_gt > 0.
inline constexpr double kSectorPhantomRatio = 0.5;

struct SectorMetrics {
  std::uint64_t count = 0;  // sectors compared
  // NaN when count == 0; the median of an even count is the mean of the middle two.
  double median_m = 0, mean_m = 0;
  // Fractions of `count` (NaN when count == 0): overruns, phantoms, predicted unknowns.
  double overrun_fraction = 0, phantom_fraction = 0, unknown_fraction = 0;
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
  std::uint64_t overruns_ = 0, phantoms_ = 0, unknowns_ = 0;
};

}  // namespace panonav::eval
