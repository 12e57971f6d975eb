# SPDX-License-Identifier: Apache-2.0
# The motor-guard example against an installed panonav (find_package), as a controller
# project would build it; scripts/check-package.sh builds and runs it in CI.
cmake_minimum_required(VERSION 3.22)
project(panonav_motor_guard_example LANGUAGES C)
# The protocol library alone: a C controller project needs nothing of the C++ library.
find_package(panonav_firmware_if 0.1 REQUIRED)
add_executable(motor_guard_replay main.c)
set_target_properties(motor_guard_replay PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)
target_compile_options(motor_guard_replay PRIVATE -Wall -Wextra -Werror -pedantic)
target_link_libraries(motor_guard_replay PRIVATE panonav::firmware_if)
