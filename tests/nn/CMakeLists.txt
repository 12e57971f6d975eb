# The planner is pure and needs nothing else of nn, so its test compiles it alone.
panonav_add_test(nn_planner_test memory_planner_test.cpp
                 ${PROJECT_SOURCE_DIR}/src/nn/memory_planner.cpp LINK panonav_base)
panonav_add_test(nn_pointwise_test pointwise_test.cpp LINK panonav_kernels panonav_base)
panonav_add_test(nn_parity_test parity_test.cpp ${PROJECT_SOURCE_DIR}/tests/common/alloc_counter.cpp)
if(PANONAV_LONG_TESTS)
  add_test(NAME nn_parity_published
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_long_parity.sh $<TARGET_FILE:nn_parity_test>
                   ${CMAKE_BINARY_DIR}/long-fixtures)
  set_tests_properties(nn_parity_published PROPERTIES LABELS long TIMEOUT 3600)
endif()
panonav_add_test(nn_engine_plan_test engine_plan_test.cpp)
panonav_add_test(nn_int8_engine_test int8_engine_test.cpp
                 ${PROJECT_SOURCE_DIR}/tests/common/alloc_counter.cpp)
if(PANONAV_WITH_IMAGE_IO)
  # Reads the sample scenes (PNG); without image I/O the input-independent checks use
  # synthetic panoramas and the accuracy check against fp32 is not built.
  target_compile_definitions(nn_int8_engine_test PRIVATE PANONAV_TEST_IMAGE_IO)
endif()
