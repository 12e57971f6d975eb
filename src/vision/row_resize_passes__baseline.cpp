// SPDX-License-Identifier: Apache-2.0
#include <cstddef>
#include <cstdint>

#include "vision/image.hpp"
#include "vision/row_resize_passes.hpp"

namespace panonav::vision::detail {
namespace {
#include "vision/row_resize_passes.inc"
}  // namespace

RowResizePasses row_resize_passes__baseline() {
  return {"baseline", vertical, horizontal};
}

RowResizePasses row_resize_passes(kernels::Isa isa) {
#if defined(__x86_64__) || defined(_M_X64)
  if (isa == kernels::Isa::kAvx2 || isa == kernels::Isa::kAvx512) return row_resize_passes__avx2();
#endif
  (void)isa;
  return row_resize_passes__baseline();
}

RowResizePasses best_row_resize_passes() {
  return row_resize_passes(kernels::selected_isa_or_scalar());
}

}  // namespace panonav::vision::detail
