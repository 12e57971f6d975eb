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
  LINK panonav_kernels panonav_base)
