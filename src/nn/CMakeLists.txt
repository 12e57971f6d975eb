panonav_add_component(nn
  graph.cpp memory_planner.cpp weight_reader.cpp fredsnet_builder.cpp conv_runner.cpp engine.cpp
  # The pointwise reference kernels live with the other references; listed here until
  # src/kernels/ takes them into its own list.
  ${PROJECT_SOURCE_DIR}/src/kernels/reference/f32_resize_bilinear__scalar.cpp
  ${PROJECT_SOURCE_DIR}/src/kernels/reference/f32_maxpool3x3s2p1__scalar.cpp
  ${PROJECT_SOURCE_DIR}/src/kernels/reference/f32_add__scalar.cpp
  ${PROJECT_SOURCE_DIR}/src/kernels/reference/f32_normalize_rgb__scalar.cpp
  ${PROJECT_SOURCE_DIR}/src/kernels/reference/f32_argmax_u8__scalar.cpp)
