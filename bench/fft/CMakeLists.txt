# SPDX-License-Identifier: Apache-2.0
add_executable(spectral_path_bench spectral_path_bench.cpp)
target_include_directories(spectral_path_bench PRIVATE ${PROJECT_SOURCE_DIR}/include
                           ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(spectral_path_bench PRIVATE panonav_spectral_study panonav_fft panonav_base
                      panonav_warnings
                      Threads::Threads)
target_compile_features(spectral_path_bench PRIVATE cxx_std_20)
