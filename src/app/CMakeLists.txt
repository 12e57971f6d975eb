# SPDX-License-Identifier: Apache-2.0
# The daemon (pipeline, configuration, backends) as a library the tests link, and the panonav
# program (subcommands), installed as bin/panonav.
# The daemon's configuration is YAML: a build without yaml-cpp gives a `run` that can only say
# so, which must be asked for (OFF), never what a missing package silently makes.
option(PANONAV_WITH_YAML "the daemon's YAML configuration (yaml-cpp)" ON)
if(PANONAV_WITH_YAML)
  find_package(yaml-cpp QUIET)
  if(NOT yaml-cpp_FOUND)
    message(FATAL_ERROR "PANONAV_WITH_YAML=ON but yaml-cpp was not found (apt-get install "
                        "libyaml-cpp-dev; libyaml-cpp-dev:arm64 for the aarch64 cross build), or "
                        "configure with -DPANONAV_WITH_YAML=OFF")
  endif()
  set(panonav_daemon_config daemon_config.cpp)
else()
  set(panonav_daemon_config daemon_config_disabled.cpp)
endif()
if(PANONAV_WITH_SYSTEMD)
  set(panonav_daemon_systemd systemd_notify.cpp)
else()
  set(panonav_daemon_systemd systemd_notify_disabled.cpp)
endif()

add_library(panonav_daemon STATIC ${panonav_daemon_config} ${panonav_daemon_systemd}
            latency_histogram.cpp perception.cpp pipeline.cpp error_log.cpp daemon_backends.cpp
            realtime.cpp overlay.cpp replay_frames.cpp self_mask_file.cpp)
# The daemon's signals, its non-blocking log and the number syntax of its configuration.
target_sources(panonav_daemon PRIVATE daemon_signals.cpp log_queue.cpp daemon_config_numbers.cpp)
target_include_directories(panonav_daemon PUBLIC ${PROJECT_SOURCE_DIR}/src
                           ${PROJECT_SOURCE_DIR}/platform ${PROJECT_SOURCE_DIR}/firmware_if)
target_link_libraries(panonav_daemon PRIVATE panonav_warnings PUBLIC panonav)
if(PANONAV_WITH_YAML)
  target_link_libraries(panonav_daemon PRIVATE yaml-cpp)
endif()
if(PANONAV_WITH_SYSTEMD)
  target_link_libraries(panonav_daemon PRIVATE PkgConfig::LIBSYSTEMD)
endif()

add_executable(panonav_cli main.cpp cli_args.cpp cli_help.cpp command_specs.cpp json_text.cpp
               cmd_infer.cpp cmd_bench.cpp cmd_sectors.cpp sectors_report.cpp cmd_eval.cpp cmd_record.cpp
               cmd_replay.cpp cmd_run.cpp cmd_calibrate.cpp cmd_inspect.cpp cmd_version.cpp
               cmd_mask.cpp network_input.cpp ply_file.cpp scene_options.cpp data_dir.cpp
               fma_peak.cpp int8_peak.cpp)
# What `panonav --version` reports, on its one source file only (a new version recompiles
# that file alone). No path and no git state: two builds of one tree print the same.
set(panonav_feature_yaml 0)
if(PANONAV_WITH_YAML)
  set(panonav_feature_yaml 1)
endif()
set(panonav_feature_libcamera 0)
if(TARGET panonav_libcamera)
  set(panonav_feature_libcamera 1)
endif()
set(panonav_feature_systemd 0)
if(PANONAV_WITH_SYSTEMD)
  set(panonav_feature_systemd 1)
endif()
set(panonav_feature_image_io 0)
if(PANONAV_WITH_IMAGE_IO)
  set(panonav_feature_image_io 1)
endif()
set_property(SOURCE cmd_version.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  PANONAV_VERSION="${PROJECT_VERSION}"
  PANONAV_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
  PANONAV_BUILD_TYPE="$<CONFIG>"
  PANONAV_FEATURE_IMAGE_IO=${panonav_feature_image_io}
  PANONAV_FEATURE_YAML=${panonav_feature_yaml}
  PANONAV_FEATURE_LIBCAMERA=${panonav_feature_libcamera}
  PANONAV_FEATURE_SYSTEMD=${panonav_feature_systemd})
set_target_properties(panonav_cli PROPERTIES OUTPUT_NAME panonav
                      RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_include_directories(panonav_cli PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/platform)
# Where the installed data lies relative to the installed program (bin/ -> share/panonav), so
# that the program finds its model and sample frames wherever the tree was installed and
# records no build path (app/data_dir.cpp).
file(RELATIVE_PATH panonav_data_from_bin ${CMAKE_INSTALL_FULL_BINDIR}
     ${CMAKE_INSTALL_FULL_DATADIR}/panonav)
target_compile_definitions(panonav_cli PRIVATE PANONAV_DATA_FROM_BIN="${panonav_data_from_bin}")
target_link_libraries(panonav_cli PRIVATE panonav_daemon panonav panonav_warnings)
install(TARGETS panonav_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# What `panonav replay` with no --model / --frames runs, and the configurations, beside it.
install(FILES ${PROJECT_SOURCE_DIR}/models/room-lite-int8.safetensors
              ${PROJECT_SOURCE_DIR}/models/room-lite.safetensors
              ${PROJECT_SOURCE_DIR}/models/demo-lite-int8.safetensors
              ${PROJECT_SOURCE_DIR}/models/demo-lite.safetensors ${PROJECT_SOURCE_DIR}/models/README.md
        DESTINATION ${CMAKE_INSTALL_DATADIR}/panonav/models)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/scenes DESTINATION ${CMAKE_INSTALL_DATADIR}/panonav/data)
install(FILES ${PROJECT_SOURCE_DIR}/config/panonav.yaml ${PROJECT_SOURCE_DIR}/config/replay.yaml
              ${PROJECT_SOURCE_DIR}/firmware_if/panonav.dbc
        DESTINATION ${CMAKE_INSTALL_DATADIR}/panonav)
