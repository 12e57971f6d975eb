// SPDX-License-Identifier: Apache-2.0
#include "nav/point_cloud.hpp"

#include <Eigen/Core>
#include <cmath>
#include <string>

#include "nav/mount_geometry.hpp"

namespace panonav::nav {

Status depth_to_points(const FreeSpaceOptions& mount, vision::DepthView depth, float scale,
                       float max_range_m, std::vector<CloudPoint>* out) {
  if (depth.data == nullptr || depth.width <= 0 || depth.height <= 0 ||
      depth.row_stride < static_cast<std::size_t>(depth.width)) {
    return invalid_argument("point cloud: empty or malformed depth map");
  }
  if (!std::isfinite(scale) || scale <= 0.0f) {
    return invalid_argument("point cloud: depth scale " + std::to_string(scale) +
                            " is not finite and > 0");
  }
  // The same rotation and rays FreeSpace uses, in double: the cloud is for looking at, not for
  // the per-frame path, so there is no reason to lose precision far from the camera.
  const Eigen::Matrix3d rotation = camera_to_robot(mount);
  const Eigen::Vector3d camera(mount.offset_x_m, mount.offset_y_m, mount.mount_height_m);
  out->clear();
  for (int v = 0; v < depth.height; ++v) {
    const float* row = depth.row(v);
    for (int u = 0; u < depth.width; ++u) {
      const float d = row[u];
      if (!std::isfinite(d) || d <= 0.0f) continue;
      const double range = static_cast<double>(d) * scale;
      if (max_range_m > 0.0f && range > max_range_m) continue;
      const Eigen::Vector3d p =
          camera + range * (rotation * equirect_ray(u, v, depth.width, depth.height));
      out->push_back({static_cast<float>(p.x()), static_cast<float>(p.y()),
                      static_cast<float>(p.z()),
                      static_cast<std::uint32_t>(v) * static_cast<std::uint32_t>(depth.width) +
                          static_cast<std::uint32_t>(u)});
    }
  }
  return Status::ok();
}

}  // namespace panonav::nav
