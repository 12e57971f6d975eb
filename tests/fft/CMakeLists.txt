# SPDX-License-Identifier: Apache-2.0
panonav_add_test(fft_test
  rfft2_forward_test.cpp rfft2_inverse_test.cpp rfft2_plan_test.cpp rfft2_golden_test.cpp
  npy_test.cpp ${PROJECT_SOURCE_DIR}/tests/common/alloc_counter.cpp
  LINK panonav_fft panonav_base)

# Not a test: prints forward + inverse times for the network's sizes.
add_executable(fft_timing fft_timing.cpp)
target_include_directories(fft_timing PRIVATE ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(fft_timing PRIVATE panonav_fft panonav_base panonav_warnings)

# The fixed-point spectral path (FixedRfft2Plan, spectral_s8): against the double DFTs, the
# Python integer model's fixtures, and the allocation counter.
panonav_add_test(fixed_fft_test
  fixed_rfft2_test.cpp fixed_fixture_test.cpp ${PROJECT_SOURCE_DIR}/tests/common/alloc_counter.cpp
  LINK panonav_spectral_study panonav_fft panonav_base)
