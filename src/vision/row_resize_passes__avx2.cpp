// SPDX-License-Identifier: Apache-2.0
// Compiled with -mavx2 (no FMA, no contraction: see row_resize_passes.inc); called only after
// best_row_resize_passes() has seen AVX2 on this CPU.
#include <cstddef>
#include <cstdint>

#include "vision/image.hpp"
#include "vision/row_resize_passes.hpp"

namespace panonav::vision::detail {
namespace {
#include "vision/row_resize_passes.inc"
}  // namespace

RowResizePasses row_resize_passes__avx2() {
  return {"avx2", vertical, horizontal};
}

}  // namespace panonav::vision::detail
