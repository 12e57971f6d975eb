# SPDX-License-Identifier: Apache-2.0
panonav_add_test(model_test
  json_test.cpp
  safetensors_test.cpp
  config_test.cpp
  tensors_test.cpp
  model_test.cpp
  fixture_model_test.cpp
  LINK panonav_model panonav_base)
