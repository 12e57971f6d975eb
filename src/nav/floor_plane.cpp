// SPDX-License-Identifier: Apache-2.0
#include "nav/floor_plane.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstddef>

namespace panonav::nav {

PlaneFit fit_floor_plane(const float* points, const float* tolerance, int n,
                         const Eigen::Vector3f& camera, int iterations) {
  PlaneFit f;
  f.points = n;
  if (n < 3) return f;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  bool have_plane = false;
  double rms = 0.0;
  for (int it = 0; it <= iterations; ++it) {
    // One pass of raw weighted moments, in double: the scatter about the mean is their
    // difference, and float sums of thousands of points would lose the plane's millimetres.
    double wsum = 0.0;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d p =
          Eigen::Map<const Eigen::Vector3f>(points + 3 * static_cast<std::ptrdiff_t>(i))
              .cast<double>() -
          centre;
      double w = 1.0;
      if (have_plane) {
        const double r = normal.dot(p) / tolerance[i];
        w = 1.0 / (1.0 + r * r);
      }
      wsum += w;
      sum += w * p;
      second.noalias() += w * p * p.transpose();
    }
    if (!(wsum > 0.0)) return f;
    const Eigen::Vector3d mean = sum / wsum;
    const Eigen::Matrix3d scatter = second - wsum * mean * mean.transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
    eig.computeDirect(scatter);
    // Collinear or coincident points leave two eigenvalues at zero: no plane.
    if (!(eig.eigenvalues()(1) > 1e-9 * eig.eigenvalues()(2))) return f;
    normal = eig.eigenvectors().col(0);
    if (normal.z() < 0.0) normal = -normal;
    // Moments are taken about the previous centre, so the next pass stays well conditioned.
    centre += mean;
    have_plane = true;
    rms = std::sqrt(std::fmax(eig.eigenvalues()(0), 0.0) / wsum);
  }
  f.ok = true;
  f.normal = normal.cast<float>();
  f.camera_height_m = static_cast<float>(normal.dot(camera.cast<double>() - centre));
  f.rms_m = static_cast<float>(rms);
  return f;
}

}  // namespace panonav::nav
