# SPDX-License-Identifier: Apache-2.0
# MJPEG frames are decoded with libjpeg-turbo, the library PANONAV_WITH_IMAGE_IO brings in;
# without it the decoder answers Unsupported and the other formats work as before.
if(PANONAV_WITH_IMAGE_IO)
  find_package(JPEG REQUIRED)
  set(panonav_vision_jpeg mjpeg_decoder.cpp jpeg_arena_memory.cpp)
else()
  set(panonav_vision_jpeg mjpeg_decoder_disabled.cpp)
endif()

# The AVX2 files get their flags alone and are called only for a kernels::Isa that includes AVX2
# (kernels/dispatch.hpp, PANONAV_ISA); FMA stays off so that every variant rounds alike and
# gives the same bits.
set(panonav_vision_simd row_resize_passes__baseline.cpp)
if(PANONAV_ARCH_X86)
  list(APPEND panonav_vision_simd yuv_to_rgb__avx2.cpp row_resize_passes__avx2.cpp)
  set_source_files_properties(yuv_to_rgb__avx2.cpp row_resize_passes__avx2.cpp PROPERTIES
    COMPILE_OPTIONS "-mavx2")
elseif(PANONAV_ARCH_ARM64)
  list(APPEND panonav_vision_simd yuv_to_rgb__neon.cpp)  # NEON is baseline on aarch64
endif()

panonav_add_component(vision rgb_image.cpp resize_taps.cpp resize.cpp colormap.cpp
                      yuv_to_rgb.cpp row_resize.cpp fisheye_calibration.cpp fisheye_remap.cpp
                      preprocessor.cpp preprocess_api.cpp ${panonav_vision_simd}
                      ${panonav_vision_jpeg})
# No multiply-add contraction: GCC fuses a * b + c into an FMA wherever the target has one
# (aarch64 always), differently per loop shape, so the resize's float results would depend on
# the ISA and on how a loop was written. Off, every variant rounds each product and sum alike.
target_compile_options(panonav_vision PRIVATE -ffp-contract=off)

if(PANONAV_WITH_IMAGE_IO)
  target_link_libraries(panonav_vision PUBLIC JPEG::JPEG)
  # The objects also go into libpanonav, whose users then need libjpeg too.
  target_link_libraries(panonav PRIVATE JPEG::JPEG)
endif()
