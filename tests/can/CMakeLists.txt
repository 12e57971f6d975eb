# SPDX-License-Identifier: Apache-2.0
panonav_add_test(can_test can_scan_sender_test.cpp can_log_bus_test.cpp
                 LINK panonav_replay panonav_vision panonav_base)
if(TARGET panonav_linux)
  panonav_add_test(socketcan_test can_tx_queue_test.cpp socketcan_test.cpp
                   LINK panonav_linux panonav_replay panonav_vision panonav_base)
endif()
