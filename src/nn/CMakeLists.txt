panonav_add_component(nn
  graph.cpp memory_planner.cpp weight_reader.cpp graph_builder.cpp fredsnet_f32_blocks.cpp
  fredsnet_s8_blocks.cpp fredsnet_builder.cpp conv_runner.cpp calibration_observer.cpp
  op_kernels.cpp engine.cpp)
