# SPDX-License-Identifier: Apache-2.0
# Camera backends. The V4L2 backend runs against a scripted fake device (no hardware); tests
# on a real device (vivid) are separate.
if(TARGET panonav_linux)
  panonav_add_test(v4l2_camera_test v4l2_camera_test.cpp
                   ${PROJECT_SOURCE_DIR}/tests/common/alloc_counter.cpp
                   LINK panonav_linux panonav_base)
  panonav_add_test(v4l2_recording_test v4l2_recording_test.cpp
                   LINK panonav_linux panonav_camera_replay panonav_base)
endif()

panonav_add_test(recording_test recording_test.cpp
                 ${PROJECT_SOURCE_DIR}/tests/common/alloc_counter.cpp
                 LINK panonav_camera_replay panonav_base)

set(panonav_folder_links panonav_camera_folder panonav_camera_replay panonav_codecs
    panonav_vision panonav_base)
panonav_add_test(timestamps_file_test timestamps_file_test.cpp LINK ${panonav_folder_links})
if(PANONAV_WITH_IMAGE_IO)
  panonav_add_test(image_folder_camera_test image_folder_camera_test.cpp
                   LINK ${panonav_folder_links})
endif()

panonav_add_test(mock_camera_test mock_camera_test.cpp
                 ${PROJECT_SOURCE_DIR}/tests/common/alloc_counter.cpp LINK panonav_base)

if(TARGET panonav_libcamera)
  panonav_add_test(libcamera_camera_test libcamera_camera_test.cpp
                   LINK panonav_libcamera panonav_base)
endif()

if(TARGET panonav_cli)
  panonav_add_test(record_cli_test record_cli_test.cpp LINK panonav_base)
  target_compile_definitions(record_cli_test PRIVATE PANONAV_CLI_PATH="$<TARGET_FILE:panonav_cli>")
  add_dependencies(record_cli_test panonav_cli)
endif()
