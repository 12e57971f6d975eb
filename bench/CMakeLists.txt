# SPDX-License-Identifier: Apache-2.0
# Micro-benchmarks (PANONAV_BUILD_BENCHMARKS=ON). Plain timing programs: they print tables of
# time and throughput per shape, ISA and thread count; nothing here asserts a time.
foreach(area fft kernels nav vision)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
