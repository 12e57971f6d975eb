# SPDX-License-Identifier: Apache-2.0
panonav_add_test(can_test can_scan_sender_test.cpp can_log_bus_test.cpp can_tx_queue_test.cpp
                 LINK panonav_can panonav_vision panonav_base)
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  panonav_add_test(socketcan_test socketcan_test.cpp LINK panonav_can panonav_vision panonav_base)
endif()
