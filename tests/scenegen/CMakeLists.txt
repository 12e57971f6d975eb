# SPDX-License-Identifier: Apache-2.0
# The generator is built only with image I/O (tools/scenegen/CMakeLists.txt).
if(TARGET panonav_scenegen_lib)
  panonav_add_test(scenegen_test ray_caster_test.cpp sector_truth_test.cpp scene_files_test.cpp
                   scene_generator_test.cpp cli_args_test.cpp free_space_agreement_test.cpp
                   mesh_sector_truth_test.cpp mesh_builder_test.cpp
                   LINK panonav_scenegen_lib)

  panonav_add_test(scenegen_cli_test scenegen_cli_test.cpp LINK panonav_base)
  target_compile_definitions(scenegen_cli_test PRIVATE
                             PANONAV_SCENEGEN_PATH="$<TARGET_FILE:panonav_scenegen>")
  add_dependencies(scenegen_cli_test panonav_scenegen)
endif()

if(PANONAV_WITH_PHOTOREAL)
  add_subdirectory(assets)
  add_subdirectory(render)
  panonav_add_test(photoreal_scene_test furnished_scene_test.cpp LINK panonav_scenegen_photoreal)
endif()
