# SPDX-License-Identifier: Apache-2.0
# Cross-compile for 32-bit Arm Linux (ARMv7-A, hard float: Debian armhf) with Debian's
# g++-arm-linux-gnueabihf. Tests run under qemu-arm (Debian's qemu-user) through
# CMAKE_CROSSCOMPILING_EMULATOR.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR armv7l)
set(CMAKE_C_COMPILER arm-linux-gnueabihf-gcc)
set(CMAKE_CXX_COMPILER arm-linux-gnueabihf-g++)
# The cross toolchain's own files, then Debian multiarch: what `apt-get install libfoo-dev:armhf`
# puts in /usr/lib/arm-linux-gnueabihf (headers in the shared /usr/include).
set(CMAKE_LIBRARY_ARCHITECTURE arm-linux-gnueabihf)
set(CMAKE_FIND_ROOT_PATH /usr/arm-linux-gnueabihf /)
# pkg-config sees the armhf .pc files only: the host's would link x86-64 libraries.
set(ENV{PKG_CONFIG_LIBDIR} /usr/lib/arm-linux-gnueabihf/pkgconfig:/usr/share/pkgconfig)
set(ENV{PKG_CONFIG_PATH} "")
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
find_program(PANONAV_QEMU_ARM qemu-arm)
if(PANONAV_QEMU_ARM)
  # -L: the cross toolchain's loader. LD_LIBRARY_PATH: its libc too, which the loader would
  # otherwise take from /lib/arm-linux-gnueabihf where Debian's libc6:armhf is installed: that
  # mismatched pair hangs in the first pthread_create.
  set(CMAKE_CROSSCOMPILING_EMULATOR ${PANONAV_QEMU_ARM} -L /usr/arm-linux-gnueabihf
      -E LD_LIBRARY_PATH=/usr/arm-linux-gnueabihf/lib)
endif()
