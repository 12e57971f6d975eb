# SPDX-License-Identifier: Apache-2.0
find_package(GTest REQUIRED)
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

foreach(area base kernels fft model nn vision app)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
