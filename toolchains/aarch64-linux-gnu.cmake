# SPDX-License-Identifier: Apache-2.0
# Cross-compile for 64-bit Arm Linux robot computers with Debian's g++-aarch64-linux-gnu.
# Tests run under qemu-aarch64 (Debian's qemu-user) through CMAKE_CROSSCOMPILING_EMULATOR.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
# The cross toolchain's own files, then Debian multiarch: what `apt-get install libfoo-dev:arm64`
# puts in /usr/lib/aarch64-linux-gnu (headers in the shared /usr/include).
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH /usr/aarch64-linux-gnu /)
# pkg-config sees the arm64 .pc files only: the host's would link x86-64 libraries (libsystemd
# was found that way, and the link failed).
set(ENV{PKG_CONFIG_LIBDIR} /usr/lib/aarch64-linux-gnu/pkgconfig:/usr/share/pkgconfig)
set(ENV{PKG_CONFIG_PATH} "")
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
find_program(PANONAV_QEMU_AARCH64 qemu-aarch64)
if(PANONAV_QEMU_AARCH64)
  # -L: the cross toolchain's loader. LD_LIBRARY_PATH: its libc too, which the loader would
  # otherwise take from /lib/aarch64-linux-gnu where Debian's libc6:arm64 is installed
  # (scripts/install-deps.sh --arm64-packages): that mismatched pair hangs in the first
  # pthread_create.
  set(CMAKE_CROSSCOMPILING_EMULATOR ${PANONAV_QEMU_AARCH64} -L /usr/aarch64-linux-gnu
      -E LD_LIBRARY_PATH=/usr/aarch64-linux-gnu/lib)
endif()
