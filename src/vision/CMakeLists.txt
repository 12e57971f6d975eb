# SPDX-License-Identifier: Apache-2.0
panonav_add_component(vision rgb_image.cpp resize_taps.cpp resize.cpp colormap.cpp)
