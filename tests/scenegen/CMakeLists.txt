# SPDX-License-Identifier: Apache-2.0
# The generator is built only with image I/O (tools/scenegen/CMakeLists.txt).
if(TARGET panonav_scenegen_lib)
  panonav_add_test(scenegen_test ray_caster_test.cpp sector_truth_test.cpp scene_files_test.cpp
                   scene_generator_test.cpp cli_args_test.cpp LINK panonav_scenegen_lib)
endif()
