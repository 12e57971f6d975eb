# SPDX-License-Identifier: Apache-2.0
panonav_add_component(fft complex_fft.cpp rfft2.cpp)
