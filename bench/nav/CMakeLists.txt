# SPDX-License-Identifier: Apache-2.0
find_package(benchmark REQUIRED)
add_executable(free_space_bench free_space_bench.cpp)
target_include_directories(free_space_bench PRIVATE ${PROJECT_SOURCE_DIR}/include
                           ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(free_space_bench PRIVATE panonav_nav panonav_base panonav_warnings
                      benchmark::benchmark Threads::Threads)
target_compile_features(free_space_bench PRIVATE cxx_std_20)
