// SPDX-License-Identifier: Apache-2.0
// The depth map's scale from the floor (docs/SECTORS.md, "Depth scale"): on confident floor
// pixels the floor plane's exact depth is known from the mount alone, so the ratio of exact to
// predicted depth measures the model's scale error there. Learned depth is weakest in scale;
// its shape is what the sectors then use.
#pragma once

#include <cmath>

namespace panonav::nav {

struct ScaleFit {
  bool ok = false;        // enough samples
  float scale = 1.0f;     // median of exact / predicted depth
  float residual = 0.0f;  // median of |ratio / scale - 1|: the typical relative depth error
  int samples = 0;
};

// Median and median absolute deviation of ratios[0, n); reorders them. The median, not a least
// squares fit: up to half the "floor" pixels may be wrong (a mislabelled box, the wall's foot)
// and the median does not move until they are the majority; it needs no iteration, no
// threshold to tune, and nth_element over a preallocated buffer allocates nothing.
ScaleFit fit_depth_scale(float* ratios, int n, int min_samples);

// Bounds a frame's fit and smooths it across frames in log space, where a scale twice too
// large and one half too small are equally far from 1.
class ScaleSmoother {
 public:
  // Returns the scale to use this frame; a frame without a fit keeps the last scale.
  float update(const ScaleFit& fit, float lo, float hi, float alpha) {
    if (fit.ok) {
      const float l = std::log(std::fmin(std::fmax(fit.scale, lo), hi));
      log_scale_ = has_ ? log_scale_ + alpha * (l - log_scale_) : l;
      has_ = true;
    }
    return has_ ? std::exp(log_scale_) : 1.0f;
  }
  void reset() { has_ = false; }

 private:
  bool has_ = false;
  float log_scale_ = 0.0f;
};

}  // namespace panonav::nav
