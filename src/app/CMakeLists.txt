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
            realtime.cpp replay_frames.cpp self_mask_file.cpp)
# The daemon's signals, its non-blocking log and the number syntax of its configuration.
target_sources(panonav_daemon PRIVATE daemon_signals.cpp log_queue.cpp daemon_config_numbers.cpp)
# The live view (app/web_view.hpp) on cpp-httplib, which Debian builds as a shared library with
# TLS and compression; its pkg-config flags must be used, since they change the classes' layout.
option(PANONAV_WITH_WEB "the daemon's live view over HTTP (cpp-httplib)" ON)
target_sources(panonav_daemon PRIVATE view_tap.cpp web_metrics.cpp web_page.cpp
               sectors_report.cpp)
if(PANONAV_WITH_WEB)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(HTTPLIB QUIET IMPORTED_TARGET GLOBAL cpp-httplib)
  if(NOT HTTPLIB_FOUND)
    message(FATAL_ERROR "PANONAV_WITH_WEB=ON but cpp-httplib was not found (apt-get install "
                        "libcpp-httplib-dev; libcpp-httplib-dev:arm64 for the aarch64 cross "
                        "build), or configure with -DPANONAV_WITH_WEB=OFF")
  endif()
  target_sources(panonav_daemon PRIVATE web_view.cpp)
  target_link_libraries(panonav_daemon PRIVATE PkgConfig::HTTPLIB)
else()
  target_sources(panonav_daemon PRIVATE web_view_disabled.cpp)
endif()
target_include_directories(panonav_daemon PUBLIC ${PROJECT_SOURCE_DIR}/src
                           ${PROJECT_SOURCE_DIR}/platform ${PROJECT_SOURCE_DIR}/firmware_if)
target_link_libraries(panonav_daemon PRIVATE panonav_warnings PUBLIC panonav)
if(PANONAV_WITH_YAML)
  target_link_libraries(panonav_daemon PRIVATE yaml-cpp)
endif()
if(PANONAV_WITH_SYSTEMD)
  target_link_libraries(panonav_daemon PRIVATE PkgConfig::LIBSYSTEMD)
endif()

# The replay's pictures (overlays with legends and text, the latency plot) are drawn with cairo,
# for the CLI only: the daemon library and the embedded library never draw. Like YAML, a build
# without it must be asked for (OFF: `replay` then writes its log and index page, no pictures).
option(PANONAV_WITH_CAIRO "the replay's overlay pictures and latency plot (cairo)" ON)
if(PANONAV_WITH_CAIRO)
  if(PkgConfig_FOUND)
    pkg_check_modules(CAIRO QUIET IMPORTED_TARGET cairo)
    # Its text goes through fontconfig, whose caches the program frees at exit (a leak checker
    # would report them otherwise): libcairo2-dev brings libfontconfig-dev.
    pkg_check_modules(FONTCONFIG QUIET IMPORTED_TARGET fontconfig)
  endif()
  if(NOT CAIRO_FOUND OR NOT FONTCONFIG_FOUND)
    message(FATAL_ERROR "PANONAV_WITH_CAIRO=ON but cairo (with fontconfig) was not found through "
                        "pkg-config (apt-get install pkg-config libcairo2-dev; libcairo2-dev:arm64 "
                        "for the aarch64 cross build), or configure with -DPANONAV_WITH_CAIRO=OFF")
  endif()
  set(panonav_overlay_drawing overlay_renderer.cpp overlay_cairo.cpp overlay_caption.cpp
      overlay_panorama.cpp overlay_depth.cpp overlay_polar.cpp latency_plot.cpp)
else()
  set(panonav_overlay_drawing overlay_disabled.cpp)
endif()
add_library(panonav_overlay STATIC ${panonav_overlay_drawing} overlay_scale.cpp scan_summary.cpp
            replay_report.cpp)
target_include_directories(panonav_overlay PUBLIC ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/platform)
target_link_libraries(panonav_overlay PRIVATE panonav_warnings PUBLIC panonav)
if(PANONAV_WITH_CAIRO)
  target_link_libraries(panonav_overlay PRIVATE PkgConfig::CAIRO PkgConfig::FONTCONFIG)
endif()

add_executable(panonav_cli main.cpp cli_args.cpp cli_help.cpp command_specs.cpp json_text.cpp
               cmd_infer.cpp cmd_bench.cpp cmd_sectors.cpp cmd_eval.cpp cmd_record.cpp
               cmd_replay.cpp cmd_run.cpp daemon_web.cpp cmd_calibrate.cpp cmd_inspect.cpp cmd_version.cpp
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
set(panonav_feature_cairo 0)
if(PANONAV_WITH_CAIRO)
  set(panonav_feature_cairo 1)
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
  PANONAV_FEATURE_SYSTEMD=${panonav_feature_systemd}
  PANONAV_FEATURE_CAIRO=${panonav_feature_cairo})
set_target_properties(panonav_cli PROPERTIES OUTPUT_NAME panonav
                      RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_include_directories(panonav_cli PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/platform)
# Where the installed data lies relative to the installed program (bin/ -> share/panonav), so
# that the program finds its model and sample frames wherever the tree was installed and
# records no build path (app/data_dir.cpp).
file(RELATIVE_PATH panonav_data_from_bin ${CMAKE_INSTALL_FULL_BINDIR}
     ${CMAKE_INSTALL_FULL_DATADIR}/panonav)
target_compile_definitions(panonav_cli PRIVATE PANONAV_DATA_FROM_BIN="${panonav_data_from_bin}")
target_link_libraries(panonav_cli PRIVATE panonav_daemon panonav_overlay panonav panonav_warnings)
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
