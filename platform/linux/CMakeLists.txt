# SPDX-License-Identifier: Apache-2.0
# Linux camera backends: V4L2 (kernel headers only, no library) and, optionally, libcamera. The
# SocketCAN bus is in platform/can with the rest of the CAN link.
panonav_add_component(linux v4l2_sys.cpp v4l2_formats.cpp v4l2_camera.cpp)
target_include_directories(panonav_linux PUBLIC ${PROJECT_SOURCE_DIR}/platform)

# The libcamera backend (optional). It is its own object library, not part of libpanonav yet:
# the installed package would have to find libcamera for its users too.
option(PANONAV_WITH_LIBCAMERA "Camera backend on libcamera (found with pkg-config)" OFF)
if(PANONAV_WITH_LIBCAMERA)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(LIBCAMERA REQUIRED IMPORTED_TARGET GLOBAL libcamera)
  add_library(panonav_libcamera OBJECT libcamera_camera.cpp)
  target_include_directories(panonav_libcamera PUBLIC ${PROJECT_SOURCE_DIR}/include
                             ${PROJECT_SOURCE_DIR}/platform)
  target_link_libraries(panonav_libcamera PRIVATE panonav_warnings PUBLIC PkgConfig::LIBCAMERA)
endif()
