# SPDX-License-Identifier: Apache-2.0
panonav_add_test(eval_test metrics_test.cpp metrics_golden_test.cpp scene_meta_test.cpp
                 ${PROJECT_SOURCE_DIR}/tests/common/alloc_counter.cpp
                 LINK panonav_eval panonav_model panonav_base)

# `panonav eval` end to end renders scenes with panonav-scenegen, so it needs both programs.
if(TARGET panonav_cli AND TARGET panonav_scenegen)
  panonav_add_test(eval_cli_test eval_cli_test.cpp LINK panonav_eval panonav_model panonav_base)
  target_compile_definitions(eval_cli_test PRIVATE
                             PANONAV_CLI_PATH="$<TARGET_FILE:panonav_cli>"
                             PANONAV_SCENEGEN_PATH="$<TARGET_FILE:panonav_scenegen>")
  add_dependencies(eval_cli_test panonav_cli panonav_scenegen)
endif()
