# SPDX-License-Identifier: Apache-2.0
add_executable(preprocess_bench preprocess_bench.cpp)
target_include_directories(preprocess_bench PRIVATE ${PROJECT_SOURCE_DIR}/include
                           ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(preprocess_bench PRIVATE panonav_vision panonav_base panonav_warnings
                      Threads::Threads)
target_compile_features(preprocess_bench PRIVATE cxx_std_20)
if(PANONAV_WITH_IMAGE_IO)
  # The MJPEG input is encoded at start-up from the same synthetic scene.
  target_compile_definitions(preprocess_bench PRIVATE PANONAV_BENCH_JPEG=1)
endif()
