# SPDX-License-Identifier: Apache-2.0
# Linux backends: SocketCAN for the CAN link (kernel headers only, no library).
panonav_add_component(linux can_tx_queue.cpp socketcan_bus.cpp)
target_include_directories(panonav_linux PUBLIC ${PROJECT_SOURCE_DIR}/platform)
