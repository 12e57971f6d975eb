# SPDX-License-Identifier: Apache-2.0
panonav_add_test(model_test
  json_test.cpp
  safetensors_test.cpp
  config_test.cpp
  tensors_test.cpp
  model_test.cpp
  fixture_model_test.cpp
  LINK panonav_model panonav_base)

# The converter on checkpoints in every layout the authors' code saves, through the engine
# (needs the CLI, image I/O and Debian's PyTorch; label python, so sanitiser and cross stages
# that run -L unit leave it out).
if(TARGET panonav_cli AND PANONAV_WITH_IMAGE_IO AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME checkpoint_layouts
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/checkpoint_layouts_test.py
                   $<TARGET_FILE:panonav_cli>)
  set_tests_properties(checkpoint_layouts PROPERTIES LABELS python TIMEOUT 600)
endif()
