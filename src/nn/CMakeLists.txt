panonav_add_component(nn
  graph.cpp memory_planner.cpp weight_reader.cpp fredsnet_builder.cpp conv_runner.cpp engine.cpp)
