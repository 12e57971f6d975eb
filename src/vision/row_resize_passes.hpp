// SPDX-License-Identifier: Apache-2.0
// The inner loops of RowResizer, one set per instruction set, chosen once at create().
#pragma once

#include <cstddef>
#include <cstdint>

#include "kernels/dispatch.hpp"

namespace panonav::vision::detail {

struct RowResizePasses {
  const char* isa;
  // acc[i] = sum_k w[k] * rows[k][i] for i < n, summed in tap order.
  void (*vertical)(const std::uint8_t* const* rows, const float* w, int taps, std::size_t n,
                   float* acc);
  // out[3 x + c] = sum_k weight[x][k] * acc[index[x][k] + c * step], for x < out_w.
  void (*horizontal)(const float* acc, std::size_t step, const std::int32_t* index,
                     const float* weight, int taps, int out_w, float* out);
};

RowResizePasses row_resize_passes__baseline();
#if defined(__x86_64__) || defined(_M_X64)
RowResizePasses row_resize_passes__avx2();  // call only where the CPU has AVX2
#endif

// The AVX2 build for kAvx2 and kAvx512 (there is no wider one), else the baseline build.
RowResizePasses row_resize_passes(kernels::Isa isa);
// row_resize_passes() of the process's ISA (kernels::selected_isa_or_scalar(): PANONAV_ISA).
RowResizePasses best_row_resize_passes();

}  // namespace panonav::vision::detail
