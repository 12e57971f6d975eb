// SPDX-License-Identifier: Apache-2.0
// The bounce light of a few samples per pixel is the grain of a render; it varies slowly over a
// surface while the textures do not, so it is filtered on its own (divided out of the
// reflectance first) and multiplied back: a joint bilateral filter guided by the exact
// per-pixel geometry, which averages along a surface and stops at its edges (another depth
// off the pixel's plane, another normal).
#pragma once

#include <vector>

#include "render/vec3.hpp"

namespace panonav::scenegen {

struct ColourParts {
  int width = 0, height = 0;
  std::vector<float> direct, modulation, incoming;  // 3 a pixel (path_tracer.hpp)
  std::vector<float> incoming_weight;               // 1 a pixel: 0 where nothing bounced
  std::vector<float> position, normal;              // 3 a pixel, the truth ray's hit
  Vec3f camera;
};

// hdr = direct + modulation * filtered incoming, H x W x 3. `radius` in pixels (each of the
// two separable passes spans 2 radius + 1); 0 leaves the incoming light as it is. Rows are
// split over `threads`; the result does not depend on how many.
void compose_colour(const ColourParts& parts, int radius, int threads, std::vector<float>& hdr);

}  // namespace panonav::scenegen
