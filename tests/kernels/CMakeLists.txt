# SPDX-License-Identifier: Apache-2.0
panonav_add_test(kernels_test
  dispatch_test.cpp
  f32_conv2d_alloc_test.cpp
  f32_conv2d_reference_test.cpp
  f32_conv2d_test.cpp
  s8_add_test.cpp
  s8_conv2d_reference_test.cpp
  s8_conv2d_test.cpp
  s8_qsim_fixture_test.cpp
  s8_requant_test.cpp
  s8_pointwise_test.cpp s8_pointwise_variants_test.cpp
  f32_resize_sum_test.cpp
  LINK panonav_kernels panonav_base)

# Its own binary: kernels_test replaces operator new for the fp32 allocation test.
panonav_add_test(s8_conv2d_alloc_test
  s8_conv2d_alloc_test.cpp
  ${PROJECT_SOURCE_DIR}/tests/common/alloc_counter.cpp
  LINK panonav_kernels panonav_base)
