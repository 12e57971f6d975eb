# SPDX-License-Identifier: Apache-2.0
# The installed API: behaviour (public_api_test), and each public header compiling on its own
# with nothing on the include path but what an installed package has (include/ and the
# protocol's headers), so that no header leans on an internal one or on an include before it.
panonav_add_test(public_api_test public_api_test.cpp)
if(PANONAV_WITH_IMAGE_IO)
  target_compile_definitions(public_api_test PRIVATE PANONAV_TEST_IMAGE_IO)
endif()

file(GLOB panonav_public_headers RELATIVE ${PROJECT_SOURCE_DIR}/include
     ${PROJECT_SOURCE_DIR}/include/panonav/*.hpp)
set(panonav_header_tus)
foreach(h ${panonav_public_headers})
  string(MAKE_C_IDENTIFIER ${h} id)
  set(tu ${CMAKE_CURRENT_BINARY_DIR}/headers/${id}.cpp)
  file(GENERATE OUTPUT ${tu} CONTENT "#include <${h}>\n#include <${h}>\n")
  list(APPEND panonav_header_tus ${tu})
endforeach()
add_library(public_headers_compile OBJECT ${panonav_header_tus})
target_include_directories(public_headers_compile PRIVATE ${PROJECT_SOURCE_DIR}/include
                           ${PROJECT_SOURCE_DIR}/firmware_if)
target_compile_options(public_headers_compile PRIVATE -Wall -Wextra -Werror -Wshadow)
target_compile_features(public_headers_compile PRIVATE cxx_std_20)
# Built with the tests (ctest runs nothing for it: compiling is the check).
add_dependencies(public_api_test public_headers_compile)
