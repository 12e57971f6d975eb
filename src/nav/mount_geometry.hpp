// SPDX-License-Identifier: Apache-2.0
// The camera mount as geometry (docs/SECTORS.md, "Frames and angles"): the camera-to-robot
// rotation, a pixel's unit ray, and where a ray meets the floor plane z = 0. Fixed-size Eigen
// types only, so these run inside compute() without allocating.
#pragma once

#include <Eigen/Core>

#include "nav/free_space_options.hpp"

namespace panonav::nav {

// Rz(yaw) * Ry(pitch) * Rx(roll): camera vectors to robot vectors.
Eigen::Matrix3d camera_to_robot(const FreeSpaceOptions& options);

// The camera-frame unit ray through equirectangular pixel (u, v) of a width x height map; u and
// v may be fractional (pixel centres are at + 0.5).
Eigen::Vector3d equirect_ray(double u, double v, int width, int height);

// Where a robot-frame ray from the camera at `camera` (z > 0) meets the floor: its horizontal
// position. Valid only for rays pointing down (ray.z() < 0).
inline Eigen::Vector2f floor_point(const Eigen::Vector3f& camera, const Eigen::Vector3f& ray) {
  const float t = camera.z() / -ray.z();
  return camera.head<2>() + t * ray.head<2>();
}

// The mount's roll and pitch implied by a floor normal measured in the robot frame of the
// configured mount (yaw is not observable from the floor): the floor normal in camera
// coordinates is the third row of the true camera-to-robot rotation.
struct ImpliedTilt {
  float roll_rad = 0.0f;
  float pitch_rad = 0.0f;
};
ImpliedTilt implied_tilt(const Eigen::Matrix3f& camera_to_robot, const Eigen::Vector3f& normal);

}  // namespace panonav::nav
