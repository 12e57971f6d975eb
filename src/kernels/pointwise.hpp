// SPDX-License-Identifier: Apache-2.0
// Former name of f32_pointwise.hpp, kept while src/nn and tests/nn include it.
#pragma once

#include "kernels/f32_pointwise.hpp"  // IWYU pragma: export
