# SPDX-License-Identifier: Apache-2.0
# Linux backends: SocketCAN for the CAN link and V4L2 for cameras (kernel headers only, no
# library).
panonav_add_component(linux can_tx_queue.cpp socketcan_bus.cpp v4l2_sys.cpp v4l2_formats.cpp
                      v4l2_camera.cpp)
target_include_directories(panonav_linux PUBLIC ${PROJECT_SOURCE_DIR}/platform)
