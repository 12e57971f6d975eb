# SPDX-License-Identifier: Apache-2.0
# Cross-compile for 64-bit Arm Linux robot computers with Debian's g++-aarch64-linux-gnu.
# Tests run under qemu-aarch64 (Debian's qemu-user) through CMAKE_CROSSCOMPILING_EMULATOR.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_FIND_ROOT_PATH /usr/aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
find_program(PANONAV_QEMU_AARCH64 qemu-aarch64)
if(PANONAV_QEMU_AARCH64)
  set(CMAKE_CROSSCOMPILING_EMULATOR ${PANONAV_QEMU_AARCH64} -L /usr/aarch64-linux-gnu)
endif()
