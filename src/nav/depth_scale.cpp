// SPDX-License-Identifier: Apache-2.0
#include "nav/depth_scale.hpp"

#include <algorithm>

namespace panonav::nav {

ScaleFit fit_depth_scale(float* ratios, int n, int min_samples) {
  ScaleFit f;
  f.samples = n;
  if (n < min_samples || n < 1) return f;
  const int mid = n / 2;
  std::nth_element(ratios, ratios + mid, ratios + n);
  const float median = ratios[mid];
  if (!(median > 0.0f)) return f;
  const float inv = 1.0f / median;
  for (int i = 0; i < n; ++i) ratios[i] = std::fabs(ratios[i] * inv - 1.0f);
  std::nth_element(ratios, ratios + mid, ratios + n);
  f.ok = true;
  f.scale = median;
  f.residual = ratios[mid];
  return f;
}

}  // namespace panonav::nav
