// SPDX-License-Identifier: Apache-2.0
// The inner loops of RowResizer, one set per instruction set, chosen once at create().
#pragma once

#include <cstddef>
#include <cstdint>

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

// AVX2 where the CPU has it, else the baseline build.
RowResizePasses best_row_resize_passes();

}  // namespace panonav::vision::detail
