// SPDX-License-Identifier: Apache-2.0
// Former name of f32_conv2d.hpp (the fp32 convolution's parameters and reference), kept while
// src/nn includes it.
#pragma once

#include "kernels/f32_conv2d.hpp"  // IWYU pragma: export
