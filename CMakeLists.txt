# SPDX-License-Identifier: Apache-2.0
cmake_minimum_required(VERSION 3.22)
project(panonav VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 99)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PANONAV_BUILD_TESTS "Build the unit tests (GoogleTest)" ON)
option(PANONAV_BUILD_CLI "Build the panonav command-line program" ON)
option(PANONAV_WITH_IMAGE_IO "PNG/JPEG reading and writing (libpng, libjpeg-turbo)" ON)
option(PANONAV_BUILD_BENCHMARKS "Build the micro-benchmarks (plain timing programs)" OFF)
option(PANONAV_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)
option(PANONAV_SANITIZE "Build everything with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(PANONAV_LONG_TESTS "Register the long tests (published model at 512x256)" OFF)
option(PANONAV_PACKAGE "The Debian package with CPack (cmake/Packaging.cmake, scripts/package.sh)" OFF)
# The daemon's systemd integration (Type=notify, watchdog) is on wherever libsystemd is found.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(LIBSYSTEMD QUIET IMPORTED_TARGET libsystemd)
endif()
option(PANONAV_WITH_SYSTEMD "systemd readiness and watchdog for 'panonav run' (libsystemd)"
       ${LIBSYSTEMD_FOUND})
if(PANONAV_WITH_SYSTEMD AND NOT LIBSYSTEMD_FOUND)
  message(FATAL_ERROR "PANONAV_WITH_SYSTEMD=ON but libsystemd was not found (apt-get install libsystemd-dev)")
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

if(PANONAV_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  # GCC's flow analysis misreads the instrumented code: with ASan it reports libstdc++'s own
  # std::regex/std::function members as maybe uninitialised (GCC 12), which -Werror would
  # turn into a failed build. The unsanitised builds keep the warning.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
endif()

# Warnings are errors on our code only (third-party headers come in as SYSTEM).
add_library(panonav_warnings INTERFACE)
target_compile_options(panonav_warnings INTERFACE -Wall -Wextra -Werror -Wshadow
                       $<$<COMPILE_LANGUAGE:CXX>:-Wnon-virtual-dtor>)

find_package(Threads REQUIRED)
# Fixed-size linear algebra for the free-space geometry (src/nav; docs/DEPENDENCIES.md). Eigen is
# header-only and the same for every architecture, so a cross build may take it from the host's
# /usr/share (the toolchain files otherwise search only the target's root).
set(panonav_package_mode ${CMAKE_FIND_ROOT_PATH_MODE_PACKAGE})
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ${panonav_package_mode})

if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  set(PANONAV_ARCH_X86 ON)
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "aarch64|arm64")
  set(PANONAV_ARCH_ARM64 ON)
endif()

add_library(panonav)
add_library(panonav::panonav ALIAS panonav)
target_include_directories(panonav
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(panonav PRIVATE $<BUILD_INTERFACE:panonav_warnings> PUBLIC Threads::Threads)
target_compile_features(panonav PUBLIC cxx_std_20)

# panonav_add_component(NAME SOURCES...): one folder of src/ as an object library
# (panonav_NAME) whose objects also go into libpanonav. Tests link just the components they
# exercise, so one folder's work in progress never blocks another's tests.
function(panonav_add_component name)
  add_library(panonav_${name} OBJECT ${ARGN})
  target_include_directories(panonav_${name}
    PUBLIC ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(panonav_${name} PRIVATE panonav_warnings PUBLIC Threads::Threads)
  target_sources(panonav PRIVATE $<TARGET_OBJECTS:panonav_${name}>)
endfunction()

# Each folder declares its component.
foreach(dir base kernels fft model nn vision nav eval)
  if(EXISTS ${PROJECT_SOURCE_DIR}/src/${dir}/CMakeLists.txt)
    add_subdirectory(src/${dir})
  endif()
endforeach()


add_subdirectory(platform/codecs)
add_subdirectory(platform/replay)
add_subdirectory(firmware_if)
add_subdirectory(platform/can)
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  add_subdirectory(platform/linux)
endif()
add_subdirectory(platform/factory)
# The public scan sender (panonav/can_scan_sender.hpp) speaks panonav_can.h: a user of the
# library gets the protocol's C library and headers with it.
target_link_libraries(panonav PUBLIC panonav_firmware_if)

if(PANONAV_BUILD_CLI)
  include(GNUInstallDirs)
  add_subdirectory(src/app)
endif()
if(PANONAV_WITH_IMAGE_IO)
  add_subdirectory(tools/scenegen)
endif()

# The integer spectral path, outside the library (tools/spectral_study/CMakeLists.txt).
if(PANONAV_BUILD_TESTS OR PANONAV_BUILD_BENCHMARKS)
  add_subdirectory(tools/spectral_study)
endif()

enable_testing()
if(PANONAV_BUILD_TESTS)
  add_subdirectory(tests)
endif()

if(PANONAV_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

if(PANONAV_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()

# Installation and the exported package: find_package(panonav) then panonav::panonav.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS panonav EXPORT panonavTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/panonav DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# The motor controller's side of the CAN protocol, freestanding C99: panonav::firmware_if, a
# package of its own (find_package(panonav_firmware_if)) so that a C-only controller project
# needs none of the C++ library's dependencies; find_package(panonav) brings it too.
install(TARGETS panonav_firmware_if EXPORT panonav_firmware_ifTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES firmware_if/panonav_can.h firmware_if/scan_assembler.h firmware_if/motor_guard.h
              firmware_if/panonav.dbc
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/panonav/firmware_if)
install(EXPORT panonav_firmware_ifTargets NAMESPACE panonav:: FILE panonav_firmware_ifTargets.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/panonav_firmware_if)
configure_package_config_file(cmake/panonav_firmware_ifConfig.cmake.in
  ${PROJECT_BINARY_DIR}/panonav_firmware_ifConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/panonav_firmware_if)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/panonav_firmware_ifConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/panonav_firmware_ifConfig.cmake
              ${PROJECT_BINARY_DIR}/panonav_firmware_ifConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/panonav_firmware_if)
install(EXPORT panonavTargets NAMESPACE panonav:: FILE panonavTargets.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/panonav)
configure_package_config_file(cmake/panonavConfig.cmake.in
  ${PROJECT_BINARY_DIR}/panonavConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/panonav)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/panonavConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/panonavConfig.cmake ${PROJECT_BINARY_DIR}/panonavConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/panonav)

# pkg-config files beside the CMake packages (panonav.pc, panonav_firmware_if.pc).
include(cmake/PkgConfig.cmake)

# The Debian package (scripts/package.sh): its extra files and the CPack settings.
if(PANONAV_PACKAGE)
  include(cmake/Packaging.cmake)
endif()
