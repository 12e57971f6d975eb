# SPDX-License-Identifier: Apache-2.0
panonav_add_test(vision_test image_test.cpp resize_test.cpp colormap_test.cpp ${PROJECT_SOURCE_DIR}/tests/common/alloc_counter.cpp
                 LINK panonav_vision panonav_base)

# Camera-frame preprocessing: conversions, the streaming resize, MJPEG, the fisheye remap and its
# calibration file, against numpy goldens (tools/make_vision_fixture.py) and analytic cases.
panonav_add_test(vision_preprocess_test preprocess_golden_test.cpp preprocess_test.cpp
                 fisheye_test.cpp yuv_simd_test.cpp ${PROJECT_SOURCE_DIR}/tests/common/alloc_counter.cpp
                 LINK panonav_vision panonav_base)

# The file-format tests and the golden comparisons (which read .npy fixtures) need
# platform/codecs, which the root CMakeLists.txt adds.
if(TARGET panonav_codecs)
  panonav_add_test(vision_golden_test resize_golden_test.cpp
                   LINK panonav_vision panonav_codecs panonav_base)
  panonav_add_test(codecs_npy_test npy_file_test.cpp LINK panonav_codecs panonav_vision panonav_base)
  if(PANONAV_WITH_IMAGE_IO)
    panonav_add_test(codecs_image_file_test image_file_test.cpp
                     LINK panonav_codecs panonav_vision panonav_base)
  else()
    panonav_add_test(codecs_image_io_disabled_test image_io_disabled_test.cpp
                     LINK panonav_codecs panonav_vision panonav_base)
  endif()
else()
  message(STATUS "tests/vision: panonav_codecs is not built; golden and file tests are off")
endif()

# Issue 18's rules for image files and camera JPEGs: damaged data fails, declared sizes are
# bounded before anything is allocated, inputs are bounded and typed before they are read, and
# outputs are written atomically, never through a symlink or onto an input.
if(TARGET panonav_codecs AND PANONAV_WITH_IMAGE_IO)
  panonav_add_test(codecs_image_rules_test jpeg_damage_test.cpp image_size_limits_test.cpp
                   image_file_rules_test.cpp LINK panonav_codecs panonav_vision panonav_base)
endif()
