// SPDX-License-Identifier: Apache-2.0
// The int8 pointwise table of each kernels::Isa: the portable build of the tapped loops
// (s8_pointwise_body.hpp) for kScalar, the per-ISA files for the others, and the tap tables.
#include <span>

#include "kernels/s8_pointwise.hpp"
#include "kernels/s8_pointwise_body.hpp"

namespace panonav::kernels {

#if defined(__x86_64__)
void s8_resize__avx2(const S8View&, const S8View&, const S8ResizeParams&, const S8ResizeTap*,
                     const S8ResizeTap*, int, int);
void s8_resize_sum__avx2(const S8View*, const S8View&, const S8ResizeSumParams&,
                         const S8ResizeTap* const*, const S8ResizeTap* const*, int, int);
void s8_add__avx2(const S8View&, const S8View&, const S8View&, const S8AddParams&, int, int);
void s8_prelu_add__avx2(const S8View&, const S8View&, const S8View&, const S8PreluAddParams&, int,
                        int);
void s8_resize__avx512(const S8View&, const S8View&, const S8ResizeParams&, const S8ResizeTap*,
                       const S8ResizeTap*, int, int);
void s8_resize_sum__avx512(const S8View*, const S8View&, const S8ResizeSumParams&,
                           const S8ResizeTap* const*, const S8ResizeTap* const*, int, int);
void s8_add__avx512(const S8View&, const S8View&, const S8View&, const S8AddParams&, int, int);
void s8_prelu_add__avx512(const S8View&, const S8View&, const S8View&, const S8PreluAddParams&, int,
                          int);
void s8_quantize__avx2(const F32View&, float, std::int32_t, const S8View&, int, int);
void s8_dequantize__avx2(const S8View&, float, std::int32_t, const F32View&, int, int);
void s8_normalize__avx2(const float*, std::size_t, const float*, const float*, float, std::int32_t,
                        const S8View&, int, int);
void s8_maxpool__avx512(const S8View&, const S8View&, int, int);
void s8_argmax__avx512(const S8View&, std::uint8_t*, int, int);
void s8_quantize__avx512(const F32View&, float, std::int32_t, const S8View&, int, int);
void s8_dequantize__avx512(const S8View&, float, std::int32_t, const F32View&, int, int);
void s8_normalize__avx512(const float*, std::size_t, const float*, const float*, float,
                          std::int32_t, const S8View&, int, int);
#endif

namespace {

void resize_portable(const S8View& in, const S8View& out, const S8ResizeParams& p,
                     const S8ResizeTap* xt, const S8ResizeTap* yt, int rb, int re) {
  body_resize_rows(in, out, p, xt, yt, rb, re);
}
void resize_sum_portable(const S8View* in, const S8View& out, const S8ResizeSumParams& p,
                         const S8ResizeTap* const* xt, const S8ResizeTap* const* yt, int rb,
                         int re) {
  body_resize_sum_rows(in, out, p, xt, yt, rb, re);
}
void add_portable(const S8View& a, const S8View& b, const S8View& out, const S8AddParams& p, int rb,
                  int re) {
  body_add_rows(a, b, out, p, rb, re);
}
void prelu_add_portable(const S8View& a, const S8View& b, const S8View& out,
                        const S8PreluAddParams& p, int rb, int re) {
  body_prelu_add_rows(a, b, out, p, rb, re);
}

const S8PointwiseKernels kVariants[] = {
    {"scalar", resize_portable, resize_sum_portable, add_portable, prelu_add_portable,
     s8_quantize_f32__scalar, s8_dequantize_f32__scalar, s8_normalize_rgb__scalar,
     s8_maxpool3x3s2p1__scalar, s8_argmax_u8__scalar},
#if defined(__x86_64__)
    {"avx2", s8_resize__avx2, s8_resize_sum__avx2, s8_add__avx2, s8_prelu_add__avx2,
     s8_quantize__avx2, s8_dequantize__avx2, s8_normalize__avx2, s8_maxpool3x3s2p1__scalar,
     s8_argmax_u8__scalar},
    {"avx512", s8_resize__avx512, s8_resize_sum__avx512, s8_add__avx512, s8_prelu_add__avx512,
     s8_quantize__avx512, s8_dequantize__avx512, s8_normalize__avx512, s8_maxpool__avx512,
     s8_argmax__avx512},
#endif
};

}  // namespace

// The AVX-512 file also uses BW, VL and DQ: Isa::kAvx512 includes them (dispatch.hpp), so the
// ISA alone decides and no CPU check is made here.
const S8PointwiseKernels& s8_pointwise_kernels(Isa isa) {
#if defined(__x86_64__)
  if (isa == Isa::kAvx512) return kVariants[2];
  if (isa == Isa::kAvx2) return kVariants[1];
#endif
  (void)isa;
  return kVariants[0];
}

std::span<const S8PointwiseKernels> s8_pointwise_variants() {
#if defined(__x86_64__)
  // kVariants is in the order kScalar, kAvx2, kAvx512, and each ISA implies the one before.
  std::size_t n = 1;
  if (isa_usable(Isa::kAvx2)) n = 2;
  if (isa_usable(Isa::kAvx512)) n = 3;
  return std::span<const S8PointwiseKernels>(kVariants, n);
#else
  return kVariants;
#endif
}

void s8_resize_taps(int in_size, int out_size, ResizeMode mode, float scale_factor,
                    S8ResizeTap* taps) {
  for (int d = 0; d < out_size; ++d)
    taps[d] = s8_resize_tap(d, in_size, out_size, mode, scale_factor);
}

}  // namespace panonav::kernels
