# SPDX-License-Identifier: Apache-2.0
# The integer spectral path (docs/QUANTISATION.md, "The spectral path in integers"): a
# fixed-point rfft2 and FastFC's spectral step in int8/int32, built and measured beside the
# engine's fp32 island. No engine operator uses it, so it is not in libpanonav: its tests
# (tests/fft fixed_fft_test), its benchmark (bench/fft) and the Python study
# (tools/fredsnet/spectral_study.py) are its users.
add_library(panonav_spectral_study STATIC fixed_rfft2.cpp spectral_s8.cpp)
target_include_directories(panonav_spectral_study PUBLIC ${PROJECT_SOURCE_DIR}/tools
                           ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(panonav_spectral_study PRIVATE panonav_warnings PUBLIC panonav_fft
                      panonav_base)
target_compile_features(panonav_spectral_study PUBLIC cxx_std_20)
# As for src/fft: the lane a channel lands in depends on the thread split, so no FMA fusing.
target_compile_options(panonav_spectral_study PRIVATE -ffp-contract=off)
