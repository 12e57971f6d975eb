# SPDX-License-Identifier: Apache-2.0
panonav_add_component(nav free_space.cpp free_space_points.cpp free_space_options.cpp
                      free_space_config.cpp free_space_keys.cpp floor_boundary.cpp depth_scale.cpp floor_plane.cpp
                      mount_geometry.cpp point_cloud.cpp sector_fusion.cpp self_mask.cpp laser_scan.cpp
                      polar_plot.cpp temporal_filter.cpp footprint.cpp free_space_api.cpp)
# The mount geometry and the plane fit use Eigen's fixed-size types (no allocation).
target_link_libraries(panonav_nav PUBLIC Eigen3::Eigen)
