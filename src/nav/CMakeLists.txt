# SPDX-License-Identifier: Apache-2.0
panonav_add_component(nav free_space.cpp free_space_options.cpp free_space_config.cpp
                      laser_scan.cpp polar_plot.cpp temporal_filter.cpp
                      footprint.cpp)
