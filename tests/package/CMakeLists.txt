# SPDX-License-Identifier: Apache-2.0
# A separate project that uses an installed panonav through find_package, as a robot
# application would. Built by scripts/check-package.sh against a temporary install.
cmake_minimum_required(VERSION 3.22)
project(panonav_consumer LANGUAGES CXX)
find_package(panonav 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE panonav::panonav)
