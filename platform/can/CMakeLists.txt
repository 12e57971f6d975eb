# SPDX-License-Identifier: Apache-2.0
# The CAN link on the daemon's side: the scan sender that encodes free-space scans with
# firmware_if's protocol, and the CanBus backends it sends through (a candump log file; SocketCAN
# with its bounded transmit queue on Linux). The live daemon and replay share all of it.
set(panonav_can_buses can_log_bus.cpp can_tx_queue.cpp)
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  # Kernel headers only, no library.
  list(APPEND panonav_can_buses socketcan_bus.cpp)
endif()
panonav_add_component(can can_scan_sender.cpp ${panonav_can_buses})
target_include_directories(panonav_can PUBLIC ${PROJECT_SOURCE_DIR}/platform)
# The sender encodes with the freestanding protocol library; its objects also go into
# libpanonav so that users of the installed library need nothing more.
target_link_libraries(panonav_can PUBLIC panonav_firmware_if)
