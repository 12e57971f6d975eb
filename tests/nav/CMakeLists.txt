# SPDX-License-Identifier: Apache-2.0
panonav_add_test(nav_test free_space_test.cpp free_space_config_test.cpp laser_scan_test.cpp
                 ${PROJECT_SOURCE_DIR}/tests/common/alloc_counter.cpp
                 LINK panonav_nav panonav_base)
