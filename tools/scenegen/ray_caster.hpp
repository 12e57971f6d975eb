// SPDX-License-Identifier: Apache-2.0
// Renders a scene as the camera's equirectangular panorama (conventions of docs/SECTORS.md:
// column u looks at azimuth pi (1 - 2 (u + 0.5) / W), row v at elevation pi/2 - pi (v + 0.5) / H,
// camera-to-world rotation Rz(yaw) Ry(pitch) Rx(roll)). Per pixel: the first surface hit along
// the ray gives the Euclidean depth in metres, the label, and a shaded colour.
#pragma once

#include <cstdint>
#include <vector>

#include "scene.hpp"

namespace panonav::scenegen {

struct Panorama {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;     // height x width x 3
  std::vector<float> depth;          // metres along the ray; +inf where nothing was hit
  std::vector<std::uint8_t> labels;  // docs/FREDSNET.md class order
};

struct RayHit {
  double t = 0.0;  // metres along the unit ray; +inf for a miss
  Label label = kUnknown;
};

// The first hit of the ray from `origin` along the unit vector `dir` (world frame).
RayHit cast_ray(const Scene& scene, const double origin[3], const double dir[3]);

// width and height must be positive.
Panorama render(const Scene& scene, int width, int height);

}  // namespace panonav::scenegen
