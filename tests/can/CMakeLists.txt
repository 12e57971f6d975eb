# SPDX-License-Identifier: Apache-2.0
panonav_add_test(can_test can_scan_sender_test.cpp can_log_bus_test.cpp
                 LINK panonav_replay panonav_vision panonav_base)
