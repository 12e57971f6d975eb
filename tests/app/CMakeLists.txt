# The program's own tests need it built, with image I/O.
if(TARGET panonav_cli AND PANONAV_WITH_IMAGE_IO)
  # The command table is compiled in, so that the help tests check every option it declares.
  panonav_add_test(cli_test cli_test.cpp ${PROJECT_SOURCE_DIR}/src/app/command_specs.cpp
                   ${PROJECT_SOURCE_DIR}/src/app/cli_args.cpp)
  target_include_directories(cli_test PRIVATE ${PROJECT_SOURCE_DIR}/platform)
  target_compile_definitions(cli_test PRIVATE PANONAV_CLI_PATH="$<TARGET_FILE:panonav_cli>"
                             PANONAV_TEST_PROJECT_VERSION="${PROJECT_VERSION}")
  add_dependencies(cli_test panonav_cli)
  panonav_add_test(cli_files_test cli_files_test.cpp)
  target_compile_definitions(cli_files_test PRIVATE PANONAV_CLI_PATH="$<TARGET_FILE:panonav_cli>")
  add_dependencies(cli_files_test panonav_cli)
  # `panonav mask` against masks known by construction (frames, recordings, painted images).
  panonav_add_test(cli_mask_test cli_mask_test.cpp)
  target_include_directories(cli_mask_test PRIVATE ${PROJECT_SOURCE_DIR}/platform)
  target_compile_definitions(cli_mask_test PRIVATE PANONAV_CLI_PATH="$<TARGET_FILE:panonav_cli>")
  add_dependencies(cli_mask_test panonav_cli)
  # `panonav replay`'s overlays, latency plot and index page.
  panonav_add_test(cli_replay_test cli_replay_test.cpp)
  target_include_directories(cli_replay_test PRIVATE ${PROJECT_SOURCE_DIR}/platform)
  target_compile_definitions(cli_replay_test PRIVATE PANONAV_CLI_PATH="$<TARGET_FILE:panonav_cli>")
  add_dependencies(cli_replay_test panonav_cli)
  # `infer --cloud` and `replay --cloud` read back by an independent PLY reader (numpy; label
  # python, so sanitiser and cross stages that run -L unit leave it out).
  if(NOT CMAKE_CROSSCOMPILING)
    add_test(NAME ply_cloud COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/tests/test_ply_cloud.py
                                    $<TARGET_FILE:panonav_cli>)
    set_tests_properties(ply_cloud PROPERTIES LABELS python TIMEOUT 300)
  endif()
endif()
if(TARGET panonav_cli AND PANONAV_WITH_IMAGE_IO)
  panonav_add_test(int8_cli_test int8_cli_test.cpp)
  target_compile_definitions(int8_cli_test PRIVATE PANONAV_CLI_PATH="$<TARGET_FILE:panonav_cli>")
  add_dependencies(int8_cli_test panonav_cli)
endif()
# The int8 peak loops of `panonav bench --peak` (no program, no image I/O needed).
panonav_add_test(int8_peak_test int8_peak_test.cpp ${PROJECT_SOURCE_DIR}/src/app/int8_peak.cpp
                 LINK panonav_kernels panonav_base)
# The option parser on its own: spellings, repeats, defaults, ranges, usage checks.
panonav_add_test(cli_args_test cli_args_test.cpp ${PROJECT_SOURCE_DIR}/src/app/cli_args.cpp
                 LINK panonav_base)
# The replay's overlay (cairo; its pixel checks skip in a build without it), its scales and
# its index page.
if(TARGET panonav_overlay)
  panonav_add_test(overlay_test overlay_scale_test.cpp overlay_render_test.cpp
                   replay_report_test.cpp LINK panonav_overlay)
endif()
