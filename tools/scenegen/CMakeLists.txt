# SPDX-License-Identifier: Apache-2.0
# panonav-scenegen: synthetic panoramas with exact ground truth. The logic is a library so that
# tests/scenegen links it; only built with PANONAV_WITH_IMAGE_IO (it writes PNG).
find_package(PNG REQUIRED)
add_library(panonav_scenegen_lib STATIC scene.cpp scene_generator.cpp ray_caster.cpp
            sector_truth.cpp depth_png.cpp scene_json.cpp scene_writer.cpp cli_args.cpp
            mesh_builder.cpp mesh_sector_truth.cpp scene_mesh.cpp)
target_include_directories(panonav_scenegen_lib
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/src
         ${PROJECT_SOURCE_DIR}/platform)
target_link_libraries(panonav_scenegen_lib PRIVATE panonav_warnings PUBLIC panonav PNG::PNG)


# The photoreal path (docs/SCENEGEN.md): furniture from the Sweet Home 3D catalogues (assets/)
# drawn by Embree (render/). Off in cross builds, where no tool runs.
include(CMakeDependentOption)
cmake_dependent_option(PANONAV_WITH_PHOTOREAL
  "Build scenegen's photoreal scenes (needs libembree-dev and libzip-dev)" ON
  "NOT CMAKE_CROSSCOMPILING" OFF)
add_executable(panonav_scenegen main.cpp)
set_target_properties(panonav_scenegen PROPERTIES OUTPUT_NAME panonav-scenegen)
target_link_libraries(panonav_scenegen PRIVATE panonav_scenegen_lib panonav PNG::PNG
                      panonav_warnings)
if(PANONAV_WITH_PHOTOREAL)
  add_subdirectory(assets)
  add_subdirectory(render)
  add_library(panonav_scenegen_photoreal STATIC scene_assembler.cpp room_plan.cpp room_shell.cpp
              furniture_roles.cpp furniture_placer.cpp robot_body.cpp furnished_scene.cpp
              wall_decor.cpp
              photoreal_writer.cpp)
  target_link_libraries(panonav_scenegen_photoreal PRIVATE panonav_warnings
                        PUBLIC panonav_scenegen_lib panonav_scenegen_assets panonav_scenegen_render)
  target_sources(panonav_scenegen PRIVATE photoreal_main.cpp)
  target_link_libraries(panonav_scenegen PRIVATE panonav_scenegen_photoreal)
else()
  target_sources(panonav_scenegen PRIVATE photoreal_main_disabled.cpp)
endif()
