// SPDX-License-Identifier: Apache-2.0
// The fp32 resize-sum build of each kernels::Isa: the AVX-512 file for kAvx512, the reference
// loops for the others.
#include "kernels/dispatch.hpp"
#include "kernels/f32_pointwise.hpp"

namespace panonav::kernels {

#if defined(__x86_64__)
void f32_resize_sum__avx512(const F32View* in, const float* scales, int n, const F32View& out,
                            int row_begin, int row_end);
#endif

namespace {

const F32ResizeSumKernel kResizeSumVariants[] = {
    {"scalar", f32_resize_sum__scalar},
#if defined(__x86_64__)
    {"avx512", f32_resize_sum__avx512},
#endif
};

}  // namespace

const F32ResizeSumKernel& f32_resize_sum_kernel(bool avx512) {
  return avx512 && isa_usable(Isa::kAvx512) ? kResizeSumVariants[1] : kResizeSumVariants[0];
}

int f32_resize_sum_variants(const F32ResizeSumKernel** out) {
  *out = kResizeSumVariants;
  return isa_usable(Isa::kAvx512) ? 2 : 1;
}

}  // namespace panonav::kernels
