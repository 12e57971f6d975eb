# SPDX-License-Identifier: Apache-2.0
add_executable(f32_conv2d_bench f32_conv2d_bench.cpp)
target_include_directories(f32_conv2d_bench PRIVATE ${PROJECT_SOURCE_DIR}/include
                           ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(f32_conv2d_bench PRIVATE panonav_kernels panonav_base panonav_warnings
                      Threads::Threads)
target_compile_features(f32_conv2d_bench PRIVATE cxx_std_20)

add_executable(s8_conv2d_bench s8_conv2d_bench.cpp)
target_include_directories(s8_conv2d_bench PRIVATE ${PROJECT_SOURCE_DIR}/include
                           ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(s8_conv2d_bench PRIVATE panonav_kernels panonav_base panonav_warnings
                      Threads::Threads)
target_compile_features(s8_conv2d_bench PRIVATE cxx_std_20)
