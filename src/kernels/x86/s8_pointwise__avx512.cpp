// SPDX-License-Identifier: Apache-2.0
// The int8 pointwise loops of s8_pointwise_body.hpp compiled for AVX-512 (F, BW, VL, DQ), and
// hand-written AVX-512 loops where the compiler's vectorisation of the body is poor. The tapped
// loops are integer only (the taps come precomputed); quantise, dequantise and normalise compute
// floats, each operation rounded as in the references (contraction off), so the bits equal the
// references'.
#include "kernels/x86/avx512_false_uninitialized.hpp"  // first: see there

#include <immintrin.h>

#include "kernels/s8_pointwise_body.hpp"

namespace panonav::kernels {
namespace {

// Channel mask of the block of 16 starting at c0.
inline __mmask16 block_mask(int c, int c0) {
  return c - c0 >= 16 ? __mmask16{0xFFFF} : static_cast<__mmask16>((1u << (c - c0)) - 1u);
}

// The final step every operator here shares, on 16 int64 sums held as the even and the odd
// lanes of two vectors (vpmuldq's layout): round(t, n) with ties away from zero, in the biased
// form (t + 2^(n-1) - [t < 0]) >> n, plus the zero point, clamped in int64 to [lo, hi] (as the
// references clamp before narrowing), then the 16 results as bytes in channel order.
struct Requant {
  __m512i half, one, zo, lo, hi;
  __m128i shift;
  Requant(int rshift, std::int32_t zero_point, std::int32_t qmin, std::int32_t qmax)
      : half(_mm512_set1_epi64(std::int64_t{1} << (rshift - 1))),
        one(_mm512_set1_epi64(1)),
        zo(_mm512_set1_epi64(zero_point)),
        lo(_mm512_set1_epi64(qmin)),
        hi(_mm512_set1_epi64(qmax)),
        shift(_mm_cvtsi32_si128(rshift)) {}
  __m512i lanes(__m512i t) const {
    const __mmask8 neg = _mm512_cmplt_epi64_mask(t, _mm512_setzero_si512());
    t = _mm512_add_epi64(t, half);
    t = _mm512_mask_sub_epi64(t, neg, t, one);
    t = _mm512_add_epi64(_mm512_sra_epi64(t, shift), zo);
    return _mm512_min_epi64(_mm512_max_epi64(t, lo), hi);
  }
  __m128i bytes(__m512i even, __m512i odd) const {
    const __m512i r =
        _mm512_mask_blend_epi32(__mmask16{0xAAAA}, lanes(even), _mm512_slli_epi64(lanes(odd), 32));
    return _mm512_cvtepi32_epi8(r);
  }
};

// acc * m for 16 int32 lanes and one multiplier (int32 in every 64-bit lane's low half), as
// exact int64 products split into even and odd lanes.
inline void mul_add_even_odd(__m512i acc, __m512i m, __m512i* even, __m512i* odd) {
  *even = _mm512_add_epi64(*even, _mm512_mul_epi32(acc, m));
  *odd = _mm512_add_epi64(*odd, _mm512_mul_epi32(_mm512_srli_epi64(acc, 32), m));
}

// The rows of a sum of n bilinear resizes (n = 1: a plain resize), see s8_resize_sum__avx512.
void resize_sum_rows(const S8View* in, const S8View& out, int n, const std::int32_t* multiplier,
                     const std::int32_t* in_zero_point, int rshift, std::int32_t out_zero_point,
                     const S8ResizeTap* const* xt, const S8ResizeTap* const* yt, int rb, int re) {
  std::int64_t zero_term = 0;
  for (int i = 0; i < n; ++i) {
    zero_term -= static_cast<std::int64_t>(multiplier[i]) * in_zero_point[i] *
                 (std::int64_t{1} << (2 * kS8ResizeWeightBits));
  }
  const Requant rq(rshift, out_zero_point, -128, 127);
  const __m512i base = _mm512_set1_epi64(zero_term);
  __m512i mult[kS8ResizeSumMaxInputs];
  for (int i = 0; i < n; ++i) mult[i] = _mm512_set1_epi64(multiplier[i]);
  const int c = out.c;
  // An input at the output's size has identity taps (source = destination, weights 2048 and
  // 0 on both axes): its tap sum is 2^22 q, so its product is (m q) << 22, exactly, from one
  // load instead of four (the heads' full-resolution mediator).
  bool identity[kS8ResizeSumMaxInputs];
  for (int i = 0; i < n; ++i) {
    bool id = true;
    for (int x = 0; x < out.w && id; ++x) {
      id = xt[i][x].i0 == x && xt[i][x].w0 == 2048 && xt[i][x].w1 == 0;
    }
    for (int y = 0; y < out.h && id; ++y) {
      id = yt[i][y].i0 == y && yt[i][y].w0 == 2048 && yt[i][y].w1 == 0;
    }
    identity[i] = id;
  }
  for (int y = rb; y < re; ++y) {
    const std::int8_t* row0[kS8ResizeSumMaxInputs];
    const std::int8_t* row1[kS8ResizeSumMaxInputs];
    std::int32_t wy0[kS8ResizeSumMaxInputs], wy1[kS8ResizeSumMaxInputs];
    for (int i = 0; i < n; ++i) {
      const S8ResizeTap ty = yt[i][y];
      row0[i] = in[i].at(ty.i0, 0);
      row1[i] = in[i].at(ty.i1, 0);
      wy0[i] = ty.w0;
      wy1[i] = ty.w1;
    }
    for (int x = 0; x < out.w; ++x) {
      std::int8_t* o = out.at(y, x);
      // The pixel's tap pointers and weights, once for all its channel blocks (the published
      // heads have 8 blocks of 16).
      const std::int8_t* q[kS8ResizeSumMaxInputs][4];
      __m512i w[kS8ResizeSumMaxInputs][4];
      for (int i = 0; i < n; ++i) {
        const std::size_t s = in[i].pixel_stride;
        if (identity[i]) {
          q[i][0] = row0[i] + static_cast<std::size_t>(x) * s;
          continue;
        }
        const S8ResizeTap tx = xt[i][x];
        const std::size_t x0 = static_cast<std::size_t>(tx.i0) * s;
        const std::size_t x1 = static_cast<std::size_t>(tx.i1) * s;
        q[i][0] = row0[i] + x0;
        q[i][1] = row0[i] + x1;
        q[i][2] = row1[i] + x0;
        q[i][3] = row1[i] + x1;
        w[i][0] = _mm512_set1_epi32(wy0[i] * tx.w0);
        w[i][1] = _mm512_set1_epi32(wy0[i] * tx.w1);
        w[i][2] = _mm512_set1_epi32(wy1[i] * tx.w0);
        w[i][3] = _mm512_set1_epi32(wy1[i] * tx.w1);
      }
      for (int c0 = 0; c0 < c; c0 += 16) {
        const __mmask16 m = block_mask(c, c0);
        __m512i even = base, odd = base;
        for (int i = 0; i < n; ++i) {
          if (identity[i]) {
            const __m512i v = _mm512_cvtepi8_epi32(_mm_maskz_loadu_epi8(m, q[i][0] + c0));
            const int kQ22 = 2 * kS8ResizeWeightBits;
            even = _mm512_add_epi64(even, _mm512_slli_epi64(_mm512_mul_epi32(v, mult[i]), kQ22));
            odd = _mm512_add_epi64(
                odd, _mm512_slli_epi64(_mm512_mul_epi32(_mm512_srli_epi64(v, 32), mult[i]), kQ22));
            continue;
          }
          __m512i acc = _mm512_setzero_si512();
          for (int t = 0; t < 4; ++t) {
            const __m512i v = _mm512_cvtepi8_epi32(_mm_maskz_loadu_epi8(m, q[i][t] + c0));
            acc = _mm512_add_epi32(acc, _mm512_mullo_epi32(v, w[i][t]));
          }
          mul_add_even_odd(acc, mult[i], &even, &odd);
        }
        _mm_mask_storeu_epi8(o + c0, m, rq.bytes(even, odd));
      }
    }
  }
}

// Runs f(offset in views[0], in views[1], in views[2], first channel, mask) over the blocks of
// 16 channels of rows [rb, re) of three views of one shape: as one flat run of bytes when
// every view is dense (pixel stride = channels: the narrow tensors then fill whole vectors;
// a block may then span pixels, and "first channel" is that of its first byte), else pixel by
// pixel.
template <typename F>
inline void for_blocks(const S8View* views, int nviews, const S8View& out, int rb, int re, F&& f) {
  bool dense = true;
  for (int v = 0; v < nviews; ++v) dense = dense && views[v].pixel_stride == std::size_t(out.c);
  if (dense) {
    const std::size_t begin = static_cast<std::size_t>(rb) * out.w * out.c;
    const std::size_t end = static_cast<std::size_t>(re) * out.w * out.c;
    for (std::size_t i = begin; i < end; i += 16) {
      const int left = end - i >= 16 ? 16 : static_cast<int>(end - i);
      f(i, i, i, i % static_cast<std::size_t>(out.c), block_mask(left, 0));
    }
    return;
  }
  for (int y = rb; y < re; ++y) {
    for (int x = 0; x < out.w; ++x) {
      for (int c0 = 0; c0 < out.c; c0 += 16) {
        const std::size_t pix = static_cast<std::size_t>(y) * out.w + x;
        f(pix * views[0].pixel_stride + c0, pix * views[1].pixel_stride + c0,
          pix * views[2].pixel_stride + c0, static_cast<std::size_t>(c0), block_mask(out.c, c0));
      }
    }
  }
}

}  // namespace

void s8_resize__avx512(const S8View& in, const S8View& out, const S8ResizeParams& p,
                       const S8ResizeTap* xt, const S8ResizeTap* yt, int rb, int re) {
  // One input of the resize-sum loop: the same rule (Q22 taps, one multiplier, one rounding
  // on the shift of s8_conv_multiplier, in [31, 62]); |m * sum w q| < 2^60, so the int64
  // sums cannot overflow.
  resize_sum_rows(&in, out, 1, &p.multiplier, &p.in_zero_point, p.rshift, p.out_zero_point, &xt,
                  &yt, rb, re);
}

// The reference's rule, rearranged without changing a bit: the four Q11 x Q11 weights of a tap
// always sum to exactly 2^22, so sum_i m_i * acc_i equals sum_i m_i * (sum w * q) minus the
// constant sum_i m_i * z_i * 2^22, which is added once per output (int64) instead of
// subtracting z from every loaded byte. sum w * q stays within int32 (|q| <= 128:
// |sum| <= 2^29), the products m_i * acc are exact int64 (vpmuldq on the even and odd lanes
// separately; |m_i| <= 2^28, so 16 inputs and the constant stay below 2^62), the rounding is
// the biased form of s8_rounding_rshift and the clamp happens in int64 before the narrowing,
// as in the reference.
void s8_resize_sum__avx512(const S8View* in, const S8View& out, const S8ResizeSumParams& p,
                           const S8ResizeTap* const* xt, const S8ResizeTap* const* yt, int rb,
                           int re) {
  resize_sum_rows(in, out, p.inputs, p.multiplier, p.in_zero_point, p.rshift, p.out_zero_point, xt,
                  yt, rb, re);
}

// s8_add's rule with the zero points folded into one int64 constant:
// (a - za) * ma + (b - zb) * mb = a * ma + b * mb - (za * ma + zb * mb), all exact (< 2^41).
void s8_add__avx512(const S8View& a, const S8View& b, const S8View& out, const S8AddParams& p,
                    int rb, int re) {
  const Requant rq(p.rshift, p.out_zero_point, p.qmin, p.qmax);
  const __m512i base =
      _mm512_set1_epi64(-(static_cast<std::int64_t>(p.a_zero_point) * p.a_multiplier +
                          static_cast<std::int64_t>(p.b_zero_point) * p.b_multiplier));
  const __m512i ma = _mm512_set1_epi64(p.a_multiplier), mb = _mm512_set1_epi64(p.b_multiplier);
  const S8View views[3] = {a, b, out};
  for_blocks(views, 3, out, rb, re,
             [&](std::size_t ia, std::size_t ib, std::size_t io, std::size_t, __mmask16 m) {
               const __m512i qa = _mm512_cvtepi8_epi32(_mm_maskz_loadu_epi8(m, a.data + ia));
               const __m512i qb = _mm512_cvtepi8_epi32(_mm_maskz_loadu_epi8(m, b.data + ib));
               __m512i even = base, odd = base;
               mul_add_even_odd(qa, ma, &even, &odd);
               mul_add_even_odd(qb, mb, &even, &odd);
               _mm_mask_storeu_epi8(out.data + io, m, rq.bytes(even, odd));
             });
}

// The PReLU add: the multiplier of a chosen per lane by the sign of a - za (the slope's on the
// negative side, per channel), then as s8_add.
void s8_prelu_add__avx512(const S8View& a, const S8View& b, const S8View& out,
                          const S8PreluAddParams& p, int rb, int re) {
  const Requant rq(p.rshift, p.out_zero_point, -128, 127);
  const __m512i za = _mm512_set1_epi32(p.a_zero_point);
  const __m512i base =
      _mm512_set1_epi64(-static_cast<std::int64_t>(p.b_zero_point) * p.b_multiplier);
  const __m512i mpos = _mm512_set1_epi32(p.a_multiplier);
  const __m512i mb = _mm512_set1_epi64(p.b_multiplier);
  const int c = out.c;
  // The per-channel multipliers repeat every c bytes: a flat run needs whole blocks of 16 to
  // hold whole channel groups, so only tensors of a multiple of 16 channels go flat.
  const S8View views[3] = {a, b, out};
  auto block = [&](std::size_t ia, std::size_t ib, std::size_t io, std::size_t ch, __mmask16 m) {
    const __m512i da =
        _mm512_sub_epi32(_mm512_cvtepi8_epi32(_mm_maskz_loadu_epi8(m, a.data + ia)), za);
    const __m512i qb = _mm512_cvtepi8_epi32(_mm_maskz_loadu_epi8(m, b.data + ib));
    const __m512i mneg = _mm512_maskz_loadu_epi32(m, p.a_neg_multiplier + ch);
    const __mmask16 neg = _mm512_cmplt_epi32_mask(da, _mm512_setzero_si512());
    const __m512i mav = _mm512_mask_blend_epi32(neg, mpos, mneg);
    __m512i even = base, odd = base;
    even = _mm512_add_epi64(even, _mm512_mul_epi32(da, mav));
    odd = _mm512_add_epi64(odd,
                           _mm512_mul_epi32(_mm512_srli_epi64(da, 32), _mm512_srli_epi64(mav, 32)));
    mul_add_even_odd(qb, mb, &even, &odd);
    _mm_mask_storeu_epi8(out.data + io, m, rq.bytes(even, odd));
  };
  if (c % 16 == 0) {
    for_blocks(views, 3, out, rb, re,
               [&](std::size_t ia, std::size_t ib, std::size_t io, std::size_t ch, __mmask16 m) {
                 block(ia, ib, io, ch, m);  // ch: a multiple of 16, so no block wraps around
               });
    return;
  }
  for (int y = rb; y < re; ++y) {
    for (int x = 0; x < out.w; ++x) {
      const std::size_t pix = static_cast<std::size_t>(y) * out.w + x;
      for (int c0 = 0; c0 < c; c0 += 16) {
        block(pix * a.pixel_stride + c0, pix * b.pixel_stride + c0, pix * out.pixel_stride + c0,
              static_cast<std::size_t>(c0), block_mask(c, c0));
      }
    }
  }
}

namespace {

// body_quantize on 16 lanes, step for step (GCC 12 leaves the body's loop scalar): the same
// IEEE division, NaN to 0 (and to the zero point at the end), the clamp to +-1024 where every
// result already saturates, truncation and the exact fraction, ties away from zero.
inline __m128i quantize16(__m512 x, __m512 scale, __m512i zp) {
  __m512 d = _mm512_div_ps(x, scale);
  const __mmask16 nan = _mm512_cmp_ps_mask(d, d, _CMP_UNORD_Q);
  d = _mm512_mask_mov_ps(d, nan, _mm512_setzero_ps());
  d = _mm512_min_ps(_mm512_max_ps(d, _mm512_set1_ps(-1024.0f)), _mm512_set1_ps(1024.0f));
  __m512i i = _mm512_cvttps_epi32(d);
  const __m512 frac = _mm512_sub_ps(d, _mm512_cvtepi32_ps(i));
  const __m512i one = _mm512_set1_epi32(1);
  i = _mm512_mask_add_epi32(i, _mm512_cmp_ps_mask(frac, _mm512_set1_ps(0.5f), _CMP_GE_OQ), i, one);
  i = _mm512_mask_sub_epi32(i, _mm512_cmp_ps_mask(frac, _mm512_set1_ps(-0.5f), _CMP_LE_OQ), i, one);
  __m512i q = _mm512_add_epi32(i, zp);
  q = _mm512_min_epi32(_mm512_max_epi32(q, _mm512_set1_epi32(-128)), _mm512_set1_epi32(127));
  q = _mm512_mask_mov_epi32(q, nan, zp);
  return _mm512_cvtepi32_epi8(q);
}

}  // namespace

void s8_quantize__avx512(const F32View& in, float scale, std::int32_t zero_point, const S8View& out,
                         int rb, int re) {
  const __m512 vs = _mm512_set1_ps(scale);
  const __m512i zp = _mm512_set1_epi32(zero_point);
  const int c = out.c;
  const bool dense = in.pixel_stride == std::size_t(c) && out.pixel_stride == std::size_t(c);
  auto run = [&](const float* i, std::int8_t* o, int n) {
    for (int k = 0; k < n; k += 16) {
      const __mmask16 m = block_mask(n, k);
      _mm_mask_storeu_epi8(o + k, m, quantize16(_mm512_maskz_loadu_ps(m, i + k), vs, zp));
    }
  };
  for (int y = rb; y < re; ++y) {
    if (dense) {
      run(in.at(y, 0), out.at(y, 0), out.w * c);
      continue;
    }
    for (int x = 0; x < out.w; ++x) run(in.at(y, x), out.at(y, x), c);
  }
}

void s8_dequantize__avx512(const S8View& in, float scale, std::int32_t zero_point,
                           const F32View& out, int rb, int re) {
  body_dequantize_rows(in, scale, zero_point, out, rb, re);
}
// (rgb - mean[c]) / std[c] on the interleaved rows: 48 floats (16 pixels) share one channel
// pattern, held in three vectors; the same subtraction and division as the reference.
void s8_normalize__avx512(const float* rgb, std::size_t rgb_row_stride, const float mean[3],
                          const float std[3], float scale, std::int32_t zero_point,
                          const S8View& out, int rb, int re) {
  if (out.pixel_stride != 3) {
    body_normalize_rows(rgb, rgb_row_stride, mean, std, scale, zero_point, out, rb, re);
    return;
  }
  float m48[48], s48[48];
  for (int j = 0; j < 48; ++j) {
    m48[j] = mean[j % 3];
    s48[j] = std[j % 3];
  }
  __m512 vm[3], vsd[3];
  for (int j = 0; j < 3; ++j) {
    vm[j] = _mm512_loadu_ps(m48 + 16 * j);
    vsd[j] = _mm512_loadu_ps(s48 + 16 * j);
  }
  const __m512 vs = _mm512_set1_ps(scale);
  const __m512i zp = _mm512_set1_epi32(zero_point);
  const int n = 3 * out.w;
  for (int y = rb; y < re; ++y) {
    const float* row = rgb + static_cast<std::size_t>(y) * rgb_row_stride;
    std::int8_t* o = out.at(y, 0);
    for (int k = 0; k < n; k += 16) {
      const __mmask16 m = block_mask(n, k);
      const int j = (k / 16) % 3;
      const __m512 v =
          _mm512_div_ps(_mm512_sub_ps(_mm512_maskz_loadu_ps(m, row + k), vm[j]), vsd[j]);
      _mm_mask_storeu_epi8(o + k, m, quantize16(v, vs, zp));
    }
  }
}

// 3x3 / 2 max pooling, 16 channels a vector; taps outside the input are skipped as in the
// reference (padding never wins), and max is exact, so the same bytes.
void s8_maxpool__avx512(const S8View& in, const S8View& out, int rb, int re) {
  const int c = out.c;
  for (int y = rb; y < re; ++y) {
    const int iy0 = 2 * y - 1;
    for (int x = 0; x < out.w; ++x) {
      const int ix0 = 2 * x - 1;
      std::int8_t* o = out.at(y, x);
      for (int c0 = 0; c0 < c; c0 += 16) {
        const __mmask16 m = block_mask(c, c0);
        __m128i v = _mm_set1_epi8(-128);
        for (int iy = iy0 < 0 ? 0 : iy0; iy <= iy0 + 2 && iy < in.h; ++iy) {
          for (int ix = ix0 < 0 ? 0 : ix0; ix <= ix0 + 2 && ix < in.w; ++ix) {
            v = _mm_max_epi8(v, _mm_maskz_loadu_epi8(m, in.at(iy, ix) + c0));
          }
        }
        _mm_mask_storeu_epi8(o + c0, m, v);
      }
    }
  }
}

// The first maximum over at most 16 channels: the maximum spread to every byte by a butterfly
// of max steps, then the lowest set bit of the equality mask. Lanes past the channels read as
// -128, which never comes before a real maximum. Wider tensors take the reference.
void s8_argmax__avx512(const S8View& in, std::uint8_t* labels, int rb, int re) {
  if (in.c > 16 || in.c < 1) {
    s8_argmax_u8__scalar(in, labels, rb, re);
    return;
  }
  const __mmask16 m = block_mask(in.c, 0);
  const __m128i floor = _mm_set1_epi8(-128);
  for (int y = rb; y < re; ++y) {
    std::uint8_t* l = labels + static_cast<std::size_t>(y) * static_cast<std::size_t>(in.w);
    for (int x = 0; x < in.w; ++x) {
      const __m128i v = _mm_mask_loadu_epi8(floor, m, in.at(y, x));
      __m128i t = _mm_max_epi8(v, _mm_shuffle_epi32(v, 0x4E));
      t = _mm_max_epi8(t, _mm_shuffle_epi32(t, 0xB1));
      t = _mm_max_epi8(t, _mm_shufflehi_epi16(_mm_shufflelo_epi16(t, 0xB1), 0xB1));
      t = _mm_max_epi8(t, _mm_or_si128(_mm_slli_epi16(t, 8), _mm_srli_epi16(t, 8)));
      const unsigned eq = _mm_mask_cmpeq_epi8_mask(m, v, t);
      l[x] = static_cast<std::uint8_t>(__builtin_ctz(eq));
    }
  }
}

}  // namespace panonav::kernels
