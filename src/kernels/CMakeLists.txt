# SPDX-License-Identifier: Apache-2.0
set(panonav_kernels_sources
  f32_resize_sum_dispatch.cpp
  s8_pointwise_dispatch.cpp
  f32_conv2d.cpp
  f32_conv2d_pack.cpp
  f32_conv2d_run.cpp
  f32_conv2d_ukernel__scalar.cpp
  reference/f32_conv2d__scalar.cpp
  reference/f32_resize_bilinear__scalar.cpp
  reference/f32_maxpool3x3s2p1__scalar.cpp
  reference/f32_add__scalar.cpp
  reference/f32_normalize_rgb__scalar.cpp
  reference/f32_argmax_u8__scalar.cpp
  s8_conv2d_packed.cpp
  s8_conv2d_run.cpp
  s8_conv2d_ukernel__scalar.cpp
  reference/s8_requant__scalar.cpp
  reference/s8_conv2d__scalar.cpp
  reference/s8_add__scalar.cpp
  reference/s8_normalize_rgb__scalar.cpp
  reference/s8_maxpool3x3s2p1__scalar.cpp
  reference/s8_resize_bilinear__scalar.cpp
  reference/s8_resize_sum__scalar.cpp
  reference/s8_prelu_add__scalar.cpp
  reference/s8_quantize_f32__scalar.cpp
  reference/s8_argmax_u8__scalar.cpp)

# Per-ISA files get their instruction-set flags alone; dispatch decides at run time whether
# their functions may be called.
if(PANONAV_ARCH_X86)
  list(APPEND panonav_kernels_sources x86/f32_conv2d_ukernel__avx2.cpp
       x86/f32_conv2d_ukernel__avx512f.cpp)
  set_source_files_properties(x86/f32_conv2d_ukernel__avx2.cpp PROPERTIES
    COMPILE_OPTIONS "-mavx2;-mfma")
  set_source_files_properties(x86/f32_conv2d_ukernel__avx512f.cpp PROPERTIES
    COMPILE_OPTIONS "-mavx512f;-mavx2;-mfma")
  list(APPEND panonav_kernels_sources x86/s8_conv2d_ukernel__avx2.cpp
       x86/s8_conv2d_ukernel__avx512vnni.cpp)
  set_source_files_properties(x86/s8_conv2d_ukernel__avx2.cpp PROPERTIES
    COMPILE_OPTIONS "-mavx2")
  # The pointwise loops (s8_pointwise_body.hpp, f32_resize_body.hpp): the float ones (quantise,
  # dequantise, normalise, the fp32 resize-sum) must round each product and sum as the
  # references do, so contraction is off whatever the flags imply.
  list(APPEND panonav_kernels_sources x86/s8_pointwise__avx2.cpp x86/s8_pointwise__avx512.cpp
       x86/f32_resize_sum__avx512.cpp)
  set_source_files_properties(x86/f32_resize_sum__avx512.cpp PROPERTIES
    COMPILE_OPTIONS "-mavx512f;-mavx2;-ffp-contract=off")
  set_source_files_properties(x86/s8_pointwise__avx2.cpp PROPERTIES
    COMPILE_OPTIONS "-mavx2;-ffp-contract=off")
  set_source_files_properties(x86/s8_pointwise__avx512.cpp PROPERTIES
    COMPILE_OPTIONS "-mavx512f;-mavx512bw;-mavx512vl;-mavx512dq;-mavx2;-ffp-contract=off")
  set_source_files_properties(x86/s8_conv2d_ukernel__avx512vnni.cpp PROPERTIES
    COMPILE_OPTIONS "-mavx512f;-mavx512bw;-mavx512vl;-mavx512vnni;-mavx2")
elseif(PANONAV_ARCH_ARM64)
  list(APPEND panonav_kernels_sources arm/f32_conv2d_ukernel__neon.cpp
       arm/s8_conv2d_ukernel__neon.cpp arm/s8_conv2d_ukernel__neondot.cpp)
  set_source_files_properties(arm/s8_conv2d_ukernel__neondot.cpp PROPERTIES
    COMPILE_OPTIONS "-march=armv8.2-a+dotprod")
endif()

panonav_add_component(kernels ${panonav_kernels_sources})

# The one ISA decision (dispatch.hpp) is also made for src/vision and src/fft, whose users link
# the base component but not the kernels: it is compiled into base (added before this folder).
target_sources(panonav_base PRIVATE dispatch.cpp)
