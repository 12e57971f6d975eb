# SPDX-License-Identifier: Apache-2.0
# Linux backends (SocketCAN for the CAN link) are declared here as component panonav_linux.
