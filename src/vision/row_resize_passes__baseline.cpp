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

RowResizePasses best_row_resize_passes() {
#if defined(__x86_64__) || defined(_M_X64)
  if (__builtin_cpu_supports("avx2")) return row_resize_passes__avx2();
#endif
  return row_resize_passes__baseline();
}

}  // namespace panonav::vision::detail
