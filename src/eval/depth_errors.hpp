// SPDX-License-Identifier: Apache-2.0
// Depth accuracy summed over every valid pixel of every frame (docs/EVAL.md): a pixel is valid
// where the ground truth is finite and > 0; the prediction is clamped to 1 mm first. Sums are in
// double, so the dataset figures are pixel-weighted, not means of per-frame means.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "panonav/status.hpp"
#include "vision/image.hpp"

namespace panonav::eval {

inline constexpr double kMinPredictedDepthM = 1e-3;
// max(p/g, g/p) below 1.25^K counts for delta K; 1.25^2 and 1.25^3 are exact in binary.
inline constexpr std::array<double, 3> kDeltaThresholds = {1.25, 1.5625, 1.953125};

struct DepthMetrics {
  std::uint64_t pixels = 0;  // valid pixels counted
  // NaN when pixels == 0.
  double mre = 0, mae = 0, rmse = 0, rmse_log = 0;
  std::array<double, 3> delta{};  // fraction within 1.25, 1.25^2, 1.25^3
};

class DepthErrors {
 public:
  // Both maps the same size; gt in metres, NaN/inf/<= 0 meaning no ground truth. The prediction
  // is multiplied by `scale` before it is clamped. Allocates nothing.
  Status add(vision::DepthView pred, vision::DepthView gt, double scale = 1.0);
  DepthMetrics result() const;

 private:
  std::uint64_t pixels_ = 0;
  double sum_rel_ = 0, sum_abs_ = 0, sum_sq_ = 0, sum_sq_log_ = 0;
  std::array<std::uint64_t, 3> within_{};
};

// The per-frame median scaling of monocular depth evaluation (docs/EVAL.md): the median of the
// ground truth over its valid pixels divided by the median of the clamped prediction over the
// same pixels (an even count's median is the mean of the middle two); NaN without valid
// pixels. `scratch` must hold 2 x the frame's pixels (its contents are overwritten); the maps
// must be the same size. Allocates nothing.
double median_scale(vision::DepthView pred, vision::DepthView gt, std::vector<double>& scratch);

}  // namespace panonav::eval
