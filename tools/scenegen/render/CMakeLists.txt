# SPDX-License-Identifier: Apache-2.0
# The photoreal renderer (docs/RENDERING.md): Embree draws a TriangleScene into an
# equirectangular panorama with exact depth and labels, then the camera effects make the colour
# look like a dual-fisheye 360 camera's. Embree is required once PANONAV_WITH_PHOTOREAL is on.
find_package(embree 3 QUIET)
if(NOT embree_FOUND)
  message(FATAL_ERROR
    "PANONAV_WITH_PHOTOREAL needs Embree 3 (Debian/Ubuntu: apt install libembree-dev), "
    "or configure with -DPANONAV_WITH_PHOTOREAL=OFF")
endif()
find_package(JPEG REQUIRED)

add_library(panonav_scenegen_render STATIC
  embree_scene.cpp
  equirect.cpp
  image_filters.cpp
  material_lookup.cpp
  path_tracer.cpp
  path_tracer_lights.cpp
  indirect_filter.cpp
  film.cpp
  photoreal_renderer.cpp
  camera_effects.cpp
  dual_fisheye_effects.cpp
  jpeg_round_trip.cpp)
target_include_directories(panonav_scenegen_render
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/.. ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/src
         ${PROJECT_SOURCE_DIR}/platform)
target_link_libraries(panonav_scenegen_render
  PRIVATE panonav_warnings
  PUBLIC panonav_scenegen_lib embree Threads::Threads)
target_compile_features(panonav_scenegen_render PUBLIC cxx_std_20)

# A furnished room built in code (the benchmark's scene, also drawn by the tests), and the
# benchmark that renders it over and over: the throughput against the target of 10 panoramas/s
# at 256 x 128 on 2 cores.
add_library(panonav_photoreal_bench_room STATIC bench/bench_room.cpp bench/bench_textures.cpp
            bench/mesh_shapes.cpp)
target_link_libraries(panonav_photoreal_bench_room PRIVATE panonav_warnings
                      PUBLIC panonav_scenegen_render)

add_executable(panonav_photoreal_bench bench/photoreal_bench.cpp)
set_target_properties(panonav_photoreal_bench PROPERTIES OUTPUT_NAME panonav-photoreal-bench)
target_link_libraries(panonav_photoreal_bench PRIVATE panonav_photoreal_bench_room
                      panonav_warnings)
