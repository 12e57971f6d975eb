# SPDX-License-Identifier: Apache-2.0
panonav_add_test(nav_test free_space_test.cpp free_space_fusion_test.cpp self_mask_test.cpp
                 mount_check_test.cpp sector_fusion_test.cpp free_space_config_test.cpp
                 laser_scan_test.cpp polar_plot_test.cpp temporal_filter_test.cpp
                 footprint_test.cpp point_cloud_test.cpp
                 ${PROJECT_SOURCE_DIR}/tests/common/alloc_counter.cpp
                 LINK panonav_nav panonav_base)

# The subcommand's own test needs the program built, with image I/O.
if(TARGET panonav_cli AND PANONAV_WITH_IMAGE_IO)
  panonav_add_test(sectors_cli_test sectors_cli_test.cpp LINK panonav_codecs panonav_vision panonav_model
                   panonav_base)
  target_include_directories(sectors_cli_test PRIVATE ${PROJECT_SOURCE_DIR}/platform)
  target_compile_definitions(sectors_cli_test PRIVATE PANONAV_CLI_PATH="$<TARGET_FILE:panonav_cli>")
  add_dependencies(sectors_cli_test panonav_cli)
  panonav_add_test(sectors_mask_cli_test sectors_mask_cli_test.cpp LINK panonav_codecs
                   panonav_vision panonav_model panonav_base)
  target_include_directories(sectors_mask_cli_test PRIVATE ${PROJECT_SOURCE_DIR}/platform)
  target_compile_definitions(sectors_mask_cli_test
                             PRIVATE PANONAV_CLI_PATH="$<TARGET_FILE:panonav_cli>")
  add_dependencies(sectors_mask_cli_test panonav_cli)
endif()
