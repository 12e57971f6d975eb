# SPDX-License-Identifier: Apache-2.0
# MJPEG frames are decoded with libjpeg-turbo, the library PANONAV_WITH_IMAGE_IO brings in;
# without it the decoder answers Unsupported and the other formats work as before.
if(PANONAV_WITH_IMAGE_IO)
  find_package(JPEG REQUIRED)
  set(panonav_vision_jpeg mjpeg_decoder.cpp jpeg_arena_memory.cpp)
else()
  set(panonav_vision_jpeg mjpeg_decoder_disabled.cpp)
endif()

panonav_add_component(vision rgb_image.cpp resize_taps.cpp resize.cpp colormap.cpp
                      yuv_to_rgb.cpp row_resize.cpp fisheye_calibration.cpp fisheye_remap.cpp
                      preprocessor.cpp ${panonav_vision_jpeg})

if(PANONAV_WITH_IMAGE_IO)
  target_link_libraries(panonav_vision PUBLIC JPEG::JPEG)
  # The objects also go into libpanonav, whose users then need libjpeg too.
  target_link_libraries(panonav PRIVATE JPEG::JPEG)
endif()
