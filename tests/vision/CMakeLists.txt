# SPDX-License-Identifier: Apache-2.0
panonav_add_test(vision_test image_test.cpp resize_test.cpp colormap_test.cpp allocation_counter.cpp
                 LINK panonav_vision panonav_base)
