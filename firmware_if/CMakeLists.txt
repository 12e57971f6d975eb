# SPDX-License-Identifier: Apache-2.0
# The CAN protocol and its reference consumer: freestanding C99 that the motor-controller
# firmware compiles on its own, so it builds with its own strict flags and none of ours.
# Standalone (cmake -S firmware_if, e.g. with toolchains/arm-none-eabi-cortex-m4.cmake) it
# builds just the library.
cmake_minimum_required(VERSION 3.22)
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  project(panonav_firmware_if LANGUAGES C)
endif()

# Objects first, so the daemon's libpanonav can carry them too; the static library is what the
# firmware and the tests link.
add_library(panonav_firmware_if_objects OBJECT panonav_can.c scan_assembler.c motor_guard.c)
target_include_directories(panonav_firmware_if_objects PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(panonav_firmware_if_objects PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                      C_EXTENSIONS OFF)
target_compile_options(panonav_firmware_if_objects PRIVATE -std=c99 -Wall -Wextra -Werror
                       -pedantic -Wshadow -Wconversion -Wdouble-promotion)
add_library(panonav_firmware_if STATIC $<TARGET_OBJECTS:panonav_firmware_if_objects>)
# Installed with panonav as panonav::firmware_if, headers in include/panonav/firmware_if
# (the root CMakeLists.txt installs it; examples/motor_guard uses it).
target_include_directories(panonav_firmware_if PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                           $<INSTALL_INTERFACE:include/panonav/firmware_if>)
set_target_properties(panonav_firmware_if PROPERTIES EXPORT_NAME firmware_if)

if(NOT CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR AND PANONAV_BUILD_TESTS)
  if(NOT CMAKE_CROSSCOMPILING)
    find_package(GTest REQUIRED)
  endif()
  include(GoogleTest)
  add_executable(firmware_if_test tests/crc8_test.cpp tests/round_trip_test.cpp
                 tests/decoder_reject_test.cpp tests/motor_guard_test.cpp tests/dbc_test.cpp)
  target_link_libraries(firmware_if_test PRIVATE panonav_firmware_if panonav_warnings
                        GTest::gtest GTest::gtest_main Threads::Threads)
  target_compile_definitions(firmware_if_test PRIVATE
    PANONAV_FIRMWARE_IF_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    PANONAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(firmware_if_test DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 120
                       PROPERTIES LABELS unit)
endif()
