# The planner is pure and needs nothing else of nn, so its test compiles it alone.
panonav_add_test(nn_planner_test memory_planner_test.cpp
                 ${PROJECT_SOURCE_DIR}/src/nn/memory_planner.cpp LINK panonav_base)
