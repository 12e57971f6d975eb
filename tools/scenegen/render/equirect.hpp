// SPDX-License-Identifier: Apache-2.0
// The equirectangular camera of ray_caster.hpp (docs/SECTORS.md), for continuous pixel
// positions: x in [0, W) across, y in [0, H) down, pixel (u, v) centred at (u + 0.5, v + 0.5).
// Azimuth pi (1 - 2 x / W), elevation pi/2 - pi y / H; camera-to-world Rz(yaw) Ry(pitch) Rx(roll).
#pragma once

#include <array>

#include "scene.hpp"

namespace panonav::scenegen {

using Vec3d = std::array<double, 3>;

struct Rotation3 {
  double m[3][3];
  Vec3d apply(const Vec3d& v) const {
    return {m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2],
            m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
            m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2]};
  }
};

Rotation3 camera_to_world(const Camera& camera);

// The unit direction in the camera frame (x forward, y left, z up) of pixel position (x, y).
Vec3d camera_direction(double x, double y, int width, int height);

}  // namespace panonav::scenegen
