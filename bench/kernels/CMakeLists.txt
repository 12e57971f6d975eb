# SPDX-License-Identifier: Apache-2.0
add_library(panonav_conv_bench_util STATIC conv_bench_util.cpp)
target_include_directories(panonav_conv_bench_util PUBLIC ${PROJECT_SOURCE_DIR}/include
                           ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(panonav_conv_bench_util PRIVATE panonav_warnings)
target_compile_features(panonav_conv_bench_util PUBLIC cxx_std_20)

foreach(bench f32_conv2d_bench s8_conv2d_bench)
  add_executable(${bench} ${bench}.cpp)
  target_link_libraries(${bench} PRIVATE panonav_conv_bench_util panonav_kernels panonav_base
                        panonav_warnings Threads::Threads)
endforeach()
