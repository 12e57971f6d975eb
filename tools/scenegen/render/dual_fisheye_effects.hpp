// SPDX-License-Identifier: Apache-2.0
// The two effects that come from the camera being two fisheyes back to back (lens A along the
// camera's +y axis, lens B along -y): vignetting that grows with the angle from the nearer lens
// axis, and the stitching seam where the two images meet (the great circle y = 0 of the camera
// frame: the meridians at azimuth 0 and 180 degrees).
#pragma once

#include <vector>

#include "render/camera_effects.hpp"

namespace panonav::scenegen {

// The angle of pixel (u, v)'s centre from the seam plane, radians in [-pi/2, pi/2]: positive on
// lens A's side (+y).
double seam_angle(int u, int v, int width, int height);

void apply_vignetting(const CameraEffects& e, std::vector<float>& rgb, int width, int height,
                      int threads = 1);

// Exposure and colour mismatch (lens B by seam_gain relative to A), blended across the band,
// with the parallax displacement and the extra blur inside the band.
void apply_seam(const CameraEffects& e, std::vector<float>& rgb, int width, int height,
                int threads = 1);

}  // namespace panonav::scenegen
