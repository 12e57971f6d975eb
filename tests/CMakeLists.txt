# SPDX-License-Identifier: Apache-2.0
# Native builds use Debian's prebuilt GoogleTest; cross builds compile Debian's GoogleTest
# sources (package googletest) for the target.
if(CMAKE_CROSSCOMPILING)
  set(PANONAV_GTEST_SRC /usr/src/googletest CACHE PATH "GoogleTest sources (Debian googletest)")
  set(INSTALL_GTEST OFF CACHE BOOL "" FORCE)
  set(BUILD_GMOCK OFF CACHE BOOL "" FORCE)
  add_subdirectory(${PANONAV_GTEST_SRC} ${CMAKE_BINARY_DIR}/googletest EXCLUDE_FROM_ALL)
else()
  find_package(GTest REQUIRED)
endif()
include(GoogleTest)

# panonav_add_test(NAME SOURCES... [LINK components-or-libs...]): one GoogleTest binary,
# registered with CTest. Without LINK it links the whole library.
function(panonav_add_test name)
  cmake_parse_arguments(T "" "" "LINK" ${ARGN})
  if(NOT T_LINK)
    set(T_LINK panonav)
  endif()
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/src
                             ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(${name} PRIVATE ${T_LINK} panonav_warnings GTest::gtest GTest::gtest_main
                        Threads::Threads)
  target_compile_definitions(${name} PRIVATE
    PANONAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PANONAV_FIXTURE_DIR="${PROJECT_SOURCE_DIR}/tests/fixtures")
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 120
                       PROPERTIES LABELS unit)
endfunction()

foreach(area base kernels fft model nn vision app nav can scenegen eval camera daemon api)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()

# Tests against the real kernel drivers (vivid, vcan), built to run inside the VM that
# tests/vm/run-vm-tests.sh boots; never registered with CTest (docs/TESTING.md).
option(PANONAV_BUILD_VM_TESTS "Build the in-VM test programs of tests/vm (vivid, vcan)" OFF)
if(PANONAV_BUILD_VM_TESTS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/vm/CMakeLists.txt)
  add_subdirectory(vm)
endif()
