# SPDX-License-Identifier: Apache-2.0
# The daemon: configuration, pipeline (end to end, faults, allocations, the soak) and the
# replay / run commands. It needs src/app, which is built with PANONAV_BUILD_CLI.
if(NOT TARGET panonav_daemon)
  return()
endif()
panonav_add_test(daemon_test config_test.cpp latency_histogram_test.cpp newest_slot_test.cpp
                 pipeline_test.cpp pipeline_fault_test.cpp realtime_test.cpp free_space_keys_test.cpp
                 perception_report_test.cpp
                 LINK panonav_daemon)
target_link_libraries(daemon_test PRIVATE panonav_firmware_if)
panonav_add_test(daemon_alloc_test pipeline_alloc_test.cpp
                 ${PROJECT_SOURCE_DIR}/tests/common/alloc_counter.cpp LINK panonav_daemon)
if(PANONAV_WITH_IMAGE_IO)
  panonav_add_test(daemon_cli_test daemon_cli_test.cpp LINK panonav_daemon)
  target_link_libraries(daemon_cli_test PRIVATE panonav_firmware_if)
  target_compile_definitions(daemon_cli_test PRIVATE PANONAV_CLI_PATH="$<TARGET_FILE:panonav_cli>")
  add_dependencies(daemon_cli_test panonav_cli)
  if(PANONAV_WITH_SYSTEMD)
    target_compile_definitions(daemon_cli_test PRIVATE PANONAV_WITH_SYSTEMD)
  endif()
  if(PANONAV_WITH_CAIRO)
    target_compile_definitions(daemon_cli_test PRIVATE PANONAV_WITH_CAIRO)
  endif()
endif()
if(PANONAV_LONG_TESTS)
  panonav_add_test(daemon_soak_test pipeline_soak_test.cpp
                   ${PROJECT_SOURCE_DIR}/tests/common/alloc_counter.cpp LINK panonav_daemon)
endif()
# The live view (cpp-httplib), its endpoints against what its sources hold.
if(PANONAV_WITH_WEB AND PANONAV_WITH_IMAGE_IO)
  panonav_add_test(daemon_web_test web_view_test.cpp LINK panonav_daemon)
  target_link_libraries(daemon_web_test PRIVATE PkgConfig::HTTPLIB)
endif()
# Random camera and bus faults over a long replay: 2,000 frames, 100,000 with the long tests.
panonav_add_test(daemon_fault_test fault_injection_test.cpp LINK panonav_daemon)
target_link_libraries(daemon_fault_test PRIVATE panonav_firmware_if)
if(PANONAV_LONG_TESTS)
  target_compile_definitions(daemon_fault_test PRIVATE PANONAV_LONG_TESTS)
endif()
# Bad frames in replayed streams through `panonav run` and `panonav replay`.
if(PANONAV_WITH_IMAGE_IO)
  panonav_add_test(daemon_replay_faults_test replay_faults_test.cpp LINK panonav_daemon)
  target_link_libraries(daemon_replay_faults_test PRIVATE panonav_firmware_if)
  target_compile_definitions(daemon_replay_faults_test PRIVATE
                             PANONAV_CLI_PATH="$<TARGET_FILE:panonav_cli>")
  add_dependencies(daemon_replay_faults_test panonav_cli)
endif()
# Reliability: the signal table, the non-blocking log, the CAN log file, the configuration files.
panonav_add_test(daemon_io_test daemon_signals_test.cpp log_queue_test.cpp can_log_file_test.cpp
                 config_file_test.cpp LINK panonav_daemon)
if(PANONAV_WITH_IMAGE_IO)
  # `panonav run` and every signal whose default action would end it; broken and stalled stderr.
  panonav_add_test(daemon_signal_test signal_cli_test.cpp LINK panonav_daemon)
  target_link_libraries(daemon_signal_test PRIVATE panonav_firmware_if)
  target_compile_definitions(daemon_signal_test PRIVATE PANONAV_CLI_PATH="$<TARGET_FILE:panonav_cli>")
  add_dependencies(daemon_signal_test panonav_cli)
endif()
