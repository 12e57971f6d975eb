// SPDX-License-Identifier: Apache-2.0
#include "nav/mount_geometry.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace panonav::nav {

Eigen::Matrix3d camera_to_robot(const FreeSpaceOptions& o) {
  using Eigen::AngleAxisd;
  using Eigen::Vector3d;
  return (AngleAxisd(o.yaw_rad, Vector3d::UnitZ()) * AngleAxisd(o.pitch_rad, Vector3d::UnitY()) *
          AngleAxisd(o.roll_rad, Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Vector3d equirect_ray(double u, double v, int width, int height) {
  constexpr double kPi = std::numbers::pi;
  // The image centre looks forward, azimuth grows to the left, row 0 looks up.
  const double az = kPi * (1.0 - 2.0 * (u + 0.5) / width);
  const double el = kPi / 2 - kPi * (v + 0.5) / height;
  return {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
}

ImpliedTilt implied_tilt(const Eigen::Matrix3f& camera_to_robot, const Eigen::Vector3f& normal) {
  // Points were put in the robot frame with the configured rotation R; the floor's normal in
  // the camera frame is then R^T n, which for R_true = Rz Ry Rx is (-sin p, cos p sin r,
  // cos p cos r) whatever the yaw.
  const Eigen::Vector3f n = (camera_to_robot.transpose() * normal).normalized();
  ImpliedTilt t;
  t.pitch_rad = std::asin(std::clamp(-n.x(), -1.0f, 1.0f));
  t.roll_rad = std::atan2(n.y(), n.z());
  return t;
}

}  // namespace panonav::nav
