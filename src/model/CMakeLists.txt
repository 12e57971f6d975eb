# SPDX-License-Identifier: Apache-2.0
panonav_add_component(model
  json.cpp
  safetensors.cpp
  fredsnet_config.cpp
  fredsnet_tensors.cpp
  file_mapping.cpp
  model.cpp)
