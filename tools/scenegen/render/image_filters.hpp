// SPDX-License-Identifier: Apache-2.0
// Filters on H x W x 3 float images in equirectangular layout, shared by the camera effects.
#pragma once

#include <vector>

namespace panonav::scenegen {

// Separable Gaussian with standard deviation `sigma_px`. Horizontally the image wraps (column
// -1 is column W - 1); vertically a row past a pole continues on the far side of it (half a
// turn around), as the sphere does. Nothing happens below 0.05 pixels. Rows are split over
// `threads`.
void gaussian_blur(std::vector<float>& rgb, int width, int height, float sigma_px, int threads = 1);

}  // namespace panonav::scenegen
