# SPDX-License-Identifier: Apache-2.0
# The programs tests/vm/run-vm-tests.sh puts into the guest's initramfs. They drive the real
# kernel drivers (vivid, vcan) and so are not registered with CTest: on the build machine they
# would find no /dev/video0 and no vcan0.
function(panonav_add_vm_test name)
  cmake_parse_arguments(T "" "" "LINK" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/src
                             ${PROJECT_SOURCE_DIR}/platform ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(${name} PRIVATE ${T_LINK} panonav_warnings GTest::gtest
                        GTest::gtest_main Threads::Threads)
endfunction()

if(TARGET panonav_linux)
  panonav_add_vm_test(vm_v4l2_test vm_v4l2_test.cpp vm_support.cpp
                      LINK panonav_linux panonav_can panonav_codecs panonav_vision panonav_base)
  panonav_add_vm_test(vm_socketcan_test vm_socketcan_test.cpp vm_support.cpp
                      LINK panonav_linux panonav_can panonav_codecs panonav_vision panonav_base)
  panonav_add_vm_test(vm_daemon_test vm_daemon_test.cpp vm_support.cpp
                      LINK panonav_can panonav_codecs panonav_vision panonav_base)
endif()
