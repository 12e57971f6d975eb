# SPDX-License-Identifier: Apache-2.0
# Camera backends. The V4L2 backend runs against a scripted fake device (no hardware); tests
# on a real device (vivid) are separate.
if(TARGET panonav_linux)
  panonav_add_test(v4l2_camera_test v4l2_camera_test.cpp
                   ${PROJECT_SOURCE_DIR}/tests/common/alloc_counter.cpp
                   LINK panonav_linux panonav_base)
endif()

panonav_add_test(recording_test recording_test.cpp
                 ${PROJECT_SOURCE_DIR}/tests/common/alloc_counter.cpp
                 LINK panonav_camera_replay panonav_base)
