// SPDX-License-Identifier: Apache-2.0
#include "eval/depth_errors.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace panonav::eval {

namespace {

// The median of v[0..n), reordering it; n > 0.
double median_of(double* v, std::size_t n) {
  const std::size_t mid = n / 2;
  std::nth_element(v, v + mid, v + n);
  const double upper = v[mid];
  if (n % 2 == 1) return upper;
  return 0.5 * (*std::max_element(v, v + mid) + upper);
}

}  // namespace

double median_scale(vision::DepthView pred, vision::DepthView gt, std::vector<double>& scratch) {
  const std::size_t pixels =
      static_cast<std::size_t>(gt.width) * static_cast<std::size_t>(gt.height);
  if (scratch.size() < 2 * pixels) return std::numeric_limits<double>::quiet_NaN();
  double* g = scratch.data();
  double* p = scratch.data() + pixels;
  std::size_t n = 0;
  for (int y = 0; y < gt.height; ++y) {
    const float* prow = pred.row(y);
    const float* grow = gt.row(y);
    for (int x = 0; x < gt.width; ++x) {
      const double gv = grow[x];
      if (!std::isfinite(gv) || gv <= 0.0) continue;
      g[n] = gv;
      p[n] = std::max(static_cast<double>(prow[x]), kMinPredictedDepthM);
      ++n;
    }
  }
  if (n == 0) return std::numeric_limits<double>::quiet_NaN();
  return median_of(g, n) / median_of(p, n);
}

Status DepthErrors::add(vision::DepthView pred, vision::DepthView gt, double scale) {
  if (pred.width != gt.width || pred.height != gt.height) {
    return invalid_argument("depth maps differ in size: prediction " + std::to_string(pred.width) +
                            "x" + std::to_string(pred.height) + ", ground truth " +
                            std::to_string(gt.width) + "x" + std::to_string(gt.height));
  }
  for (int y = 0; y < gt.height; ++y) {
    const float* prow = pred.row(y);
    const float* grow = gt.row(y);
    for (int x = 0; x < gt.width; ++x) {
      const double g = grow[x];
      if (!std::isfinite(g) || g <= 0.0) continue;
      const double p = std::max(scale * static_cast<double>(prow[x]), kMinPredictedDepthM);
      const double diff = p - g;
      const double log_diff = std::log(p) - std::log(g);
      const double ratio = std::max(p / g, g / p);
      ++pixels_;
      sum_rel_ += std::abs(diff) / g;
      sum_abs_ += std::abs(diff);
      sum_sq_ += diff * diff;
      sum_sq_log_ += log_diff * log_diff;
      for (std::size_t k = 0; k < kDeltaThresholds.size(); ++k) {
        if (ratio < kDeltaThresholds[k]) ++within_[k];
      }
    }
  }
  return Status::ok();
}

DepthMetrics DepthErrors::result() const {
  DepthMetrics m;
  m.pixels = pixels_;
  if (pixels_ == 0) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    m.mre = m.mae = m.rmse = m.rmse_log = nan;
    m.delta = {nan, nan, nan};
    return m;
  }
  const auto n = static_cast<double>(pixels_);
  m.mre = sum_rel_ / n;
  m.mae = sum_abs_ / n;
  m.rmse = std::sqrt(sum_sq_ / n);
  m.rmse_log = std::sqrt(sum_sq_log_ / n);
  for (std::size_t k = 0; k < m.delta.size(); ++k) {
    m.delta[k] = static_cast<double>(within_[k]) / n;
  }
  return m;
}

}  // namespace panonav::eval
