// SPDX-License-Identifier: Apache-2.0
// Compiled with -mavx2 (no FMA, no contraction: see row_resize_passes.inc); chosen only for a
// kernels::Isa that includes AVX2, which dispatch.hpp has checked against the CPU.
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
