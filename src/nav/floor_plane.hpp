// SPDX-License-Identifier: Apache-2.0
// The floor plane fitted to depth points, for the mount self-check (docs/SECTORS.md, "Mount
// self-check"): its normal gives the camera's actual roll and pitch, its distance the camera's
// height. Fixed-size Eigen types; nothing allocates.
#pragma once

#include <Eigen/Core>

namespace panonav::nav {

struct PlaneFit {
  bool ok = false;
  Eigen::Vector3f normal = Eigen::Vector3f::UnitZ();  // unit, pointing up (z >= 0)
  float camera_height_m = 0.0f;                       // the camera's distance above the plane
  float rms_m = 0.0f;                                 // weighted RMS distance of the points from it
  int points = 0;
};

// Weighted least squares (smallest eigenvector of the weighted scatter) re-weighted a few times
// with Cauchy weights of scale tolerance[i]: IRLS, so a mislabelled object among the floor
// points is down-weighted instead of tilting the plane. Exact on exact points; needs >= 3
// points that are not collinear.
// points: x, y, z of point i at 3 i.
PlaneFit fit_floor_plane(const float* points, const float* tolerance, int n,
                         const Eigen::Vector3f& camera, int iterations = 2);

}  // namespace panonav::nav
