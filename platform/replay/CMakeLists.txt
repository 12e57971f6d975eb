# SPDX-License-Identifier: Apache-2.0
# File-backed inputs and outputs for replay and debugging. The PNG/JPEG codecs need libpng and
# libjpeg-turbo, so they are built only with PANONAV_WITH_IMAGE_IO; without it the same API
# answers Unsupported.
if(PANONAV_WITH_IMAGE_IO)
  find_package(PNG REQUIRED)
  find_package(JPEG REQUIRED)
  set(panonav_replay_codecs png_codec.cpp jpeg_codec.cpp)
else()
  set(panonav_replay_codecs image_codecs_disabled.cpp)
endif()

# Raw recordings and their replay need nothing but base, so they are a component of their own.
panonav_add_component(camera_replay recording_format.cpp recording_writer.cpp
                      recording_camera.cpp replay_pacer.cpp)
target_include_directories(panonav_camera_replay PUBLIC ${PROJECT_SOURCE_DIR}/platform)
# Image-folder replay decodes with the codecs of panonav_replay and paces like the recordings.
panonav_add_component(camera_folder image_folder_camera.cpp timestamps_file.cpp)
target_include_directories(panonav_camera_folder PUBLIC ${PROJECT_SOURCE_DIR}/platform)

panonav_add_component(replay file_bytes.cpp npy_file.cpp image_file.cpp ${panonav_replay_codecs}
                      can_log_bus.cpp can_scan_sender.cpp)
target_include_directories(panonav_replay PUBLIC ${PROJECT_SOURCE_DIR}/platform)
# The CAN sender encodes with the freestanding protocol library; its objects also go into
# libpanonav so that users of the installed library need nothing more.
target_link_libraries(panonav_replay PUBLIC panonav_firmware_if)
target_sources(panonav PRIVATE $<TARGET_OBJECTS:panonav_firmware_if_objects>)

if(PANONAV_WITH_IMAGE_IO)
  target_link_libraries(panonav_replay PUBLIC PNG::PNG JPEG::JPEG)
  # The objects also go into libpanonav, whose users then need the codecs too.
  target_link_libraries(panonav PRIVATE PNG::PNG JPEG::JPEG)
endif()
