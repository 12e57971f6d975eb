# The program's own tests need it built, with image I/O.
if(TARGET panonav_cli AND PANONAV_WITH_IMAGE_IO)
  panonav_add_test(cli_test cli_test.cpp)
  target_include_directories(cli_test PRIVATE ${PROJECT_SOURCE_DIR}/platform)
  target_compile_definitions(cli_test PRIVATE PANONAV_CLI_PATH="$<TARGET_FILE:panonav_cli>")
  add_dependencies(cli_test panonav_cli)
endif()
