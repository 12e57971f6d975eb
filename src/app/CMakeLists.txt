# SPDX-License-Identifier: Apache-2.0
# The panonav program (subcommands). Installed as bin/panonav.
add_executable(panonav_cli main.cpp cli_args.cpp cmd_infer.cpp cmd_bench.cpp cmd_sectors.cpp cmd_eval.cpp
               cmd_record.cpp fma_peak.cpp)
set_target_properties(panonav_cli PROPERTIES OUTPUT_NAME panonav
                      RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_include_directories(panonav_cli PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/platform)
target_link_libraries(panonav_cli PRIVATE panonav panonav_warnings)
install(TARGETS panonav_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
