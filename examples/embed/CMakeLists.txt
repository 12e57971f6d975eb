# SPDX-License-Identifier: Apache-2.0
# The embedding example against an installed panonav (find_package), as a robot application
# would build it; scripts/check-package.sh builds and runs it in CI.
cmake_minimum_required(VERSION 3.22)
project(panonav_embed_example LANGUAGES CXX)
find_package(panonav 0.1 REQUIRED)
add_executable(embed main.cpp)
target_compile_options(embed PRIVATE -Wall -Wextra -Werror)
target_link_libraries(embed PRIVATE panonav::panonav)
