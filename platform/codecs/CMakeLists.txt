# SPDX-License-Identifier: Apache-2.0
# File codecs: PNG and JPEG images, npy arrays and the bounded whole-file reads under them. The
# replay cameras, the CLI's file inputs and outputs, scenegen and the tests all read through
# these. The PNG/JPEG codecs need libpng and libjpeg-turbo, so they are built only with
# PANONAV_WITH_IMAGE_IO; without it the same API answers Unsupported.
if(PANONAV_WITH_IMAGE_IO)
  find_package(PNG REQUIRED)
  find_package(JPEG REQUIRED)
  set(panonav_image_codecs png_codec.cpp jpeg_codec.cpp jpeg_encoder.cpp)
else()
  set(panonav_image_codecs image_codecs_disabled.cpp)
endif()

panonav_add_component(codecs file_bytes.cpp npy_file.cpp image_file.cpp image_io_api.cpp
                      ${panonav_image_codecs})
target_include_directories(panonav_codecs PUBLIC ${PROJECT_SOURCE_DIR}/platform)
if(PANONAV_WITH_IMAGE_IO)
  target_link_libraries(panonav_codecs PUBLIC PNG::PNG JPEG::JPEG)
  # The objects also go into libpanonav, whose users then need the codecs too.
  target_link_libraries(panonav PRIVATE PNG::PNG JPEG::JPEG)
endif()
