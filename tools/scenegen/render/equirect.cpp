// SPDX-License-Identifier: Apache-2.0
#include "render/equirect.hpp"

#include <cmath>
#include <numbers>

namespace panonav::scenegen {

Rotation3 camera_to_world(const Camera& c) {
  const double cy = std::cos(c.yaw), sy = std::sin(c.yaw);
  const double cp = std::cos(c.pitch), sp = std::sin(c.pitch);
  const double cr = std::cos(c.roll), sr = std::sin(c.roll);
  Rotation3 r;
  r.m[0][0] = cy * cp;
  r.m[0][1] = cy * sp * sr - sy * cr;
  r.m[0][2] = cy * sp * cr + sy * sr;
  r.m[1][0] = sy * cp;
  r.m[1][1] = sy * sp * sr + cy * cr;
  r.m[1][2] = sy * sp * cr - cy * sr;
  r.m[2][0] = -sp;
  r.m[2][1] = cp * sr;
  r.m[2][2] = cp * cr;
  return r;
}

Vec3d camera_direction(double x, double y, int width, int height) {
  const double az = std::numbers::pi * (1.0 - 2.0 * x / width);
  const double el = std::numbers::pi / 2 - std::numbers::pi * y / height;
  const double ce = std::cos(el);
  return {ce * std::cos(az), ce * std::sin(az), std::sin(el)};
}

}  // namespace panonav::scenegen
