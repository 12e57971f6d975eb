# SPDX-License-Identifier: Apache-2.0
# File-backed cameras for replay and debugging: raw recordings and image folders.

# Raw recordings and their replay need nothing but base, so they are a component of their own.
panonav_add_component(camera_replay recording_format.cpp recording_writer.cpp
                      recording_camera.cpp replay_pacer.cpp)
target_include_directories(panonav_camera_replay PUBLIC ${PROJECT_SOURCE_DIR}/platform)
# Image-folder replay decodes with platform/codecs and paces like the recordings.
panonav_add_component(camera_folder image_folder_camera.cpp timestamps_file.cpp)
target_include_directories(panonav_camera_folder PUBLIC ${PROJECT_SOURCE_DIR}/platform)
