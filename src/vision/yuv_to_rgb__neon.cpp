// SPDX-License-Identifier: Apache-2.0
// YUV rows -> RGB planes with NEON (every aarch64 CPU), sixteen pixels per step, in the same
// int32 arithmetic as the scalar reference so the bytes are identical. vld4 / vld2 split the
// even and odd pixels of each pair, which share one U and V; both halves are computed with
// widening multiply-accumulates, shifted, narrowed with saturation (the reference's clamp) and
// zipped back into pixel order.
#if defined(__aarch64__)
#include <arm_neon.h>

#include "vision/yuv_to_rgb.hpp"

namespace panonav::vision {
namespace {

struct Coef {
  int16x4_t ys, rv, ngu, ngv, bu2;
  int16x8_t y_offset, c128;
  int32x4_t round;
};

Coef make_coef(const YuvCoefficients& c) {
  return {vdup_n_s16(static_cast<std::int16_t>(c.y_scale)),
          vdup_n_s16(static_cast<std::int16_t>(c.r_v)),
          vdup_n_s16(static_cast<std::int16_t>(-c.g_u)),
          vdup_n_s16(static_cast<std::int16_t>(-c.g_v)),
          vdup_n_s16(static_cast<std::int16_t>(c.b_u / 2)),
          vdupq_n_s16(static_cast<std::int16_t>(c.y_offset)),
          vdupq_n_s16(128),
          vdupq_n_s32(1 << (kYuvFractionBits - 1))};
}

// a * ca + b * cb + round, >> 14, for four lanes.
inline int32x4_t term2(int16x4_t a, int16x4_t ca, int16x4_t b, int16x4_t cb, int32x4_t round) {
  return vshrq_n_s32(vmlal_s16(vmlal_s16(round, a, ca), b, cb), kYuvFractionBits);
}

inline int32x4_t term3(int16x4_t a, int16x4_t ca, int16x4_t b, int16x4_t cb, int16x4_t c,
                       int16x4_t cc, int32x4_t round) {
  return vshrq_n_s32(vmlal_s16(vmlal_s16(vmlal_s16(round, a, ca), b, cb), c, cc), kYuvFractionBits);
}

inline uint8x8_t to_u8(int32x4_t lo, int32x4_t hi) {
  return vqmovun_s16(vcombine_s16(vqmovn_s32(lo), vqmovn_s32(hi)));
}

// y: 8 luma samples of one parity (even or odd pixels), u2 = 2 U', v = V' of their pairs.
inline void convert8(int16x8_t y, int16x8_t u, int16x8_t u2, int16x8_t v, const Coef& k,
                     uint8x8_t* r, uint8x8_t* g, uint8x8_t* b) {
  const int16x4_t yl = vget_low_s16(y), yh = vget_high_s16(y);
  const int16x4_t ul = vget_low_s16(u), uh = vget_high_s16(u);
  const int16x4_t u2l = vget_low_s16(u2), u2h = vget_high_s16(u2);
  const int16x4_t vl = vget_low_s16(v), vh = vget_high_s16(v);
  *r = to_u8(term2(yl, k.ys, vl, k.rv, k.round), term2(yh, k.ys, vh, k.rv, k.round));
  *g = to_u8(term3(yl, k.ys, ul, k.ngu, vl, k.ngv, k.round),
             term3(yh, k.ys, uh, k.ngu, vh, k.ngv, k.round));
  *b = to_u8(term2(yl, k.ys, u2l, k.bu2, k.round), term2(yh, k.ys, u2h, k.bu2, k.round));
}

inline void convert16(uint8x8_t y_even, uint8x8_t y_odd, uint8x8_t u8, uint8x8_t v8, const Coef& k,
                      std::uint8_t* r, std::uint8_t* g, std::uint8_t* b) {
  const int16x8_t u = vsubq_s16(vreinterpretq_s16_u16(vmovl_u8(u8)), k.c128);
  const int16x8_t v = vsubq_s16(vreinterpretq_s16_u16(vmovl_u8(v8)), k.c128);
  const int16x8_t u2 = vaddq_s16(u, u);
  const int16x8_t ye = vsubq_s16(vreinterpretq_s16_u16(vmovl_u8(y_even)), k.y_offset);
  const int16x8_t yo = vsubq_s16(vreinterpretq_s16_u16(vmovl_u8(y_odd)), k.y_offset);
  uint8x8_t re, ge, be, ro, go, bo;
  convert8(ye, u, u2, v, k, &re, &ge, &be);
  convert8(yo, u, u2, v, k, &ro, &go, &bo);
  const uint8x8x2_t rz = vzip_u8(re, ro), gz = vzip_u8(ge, go), bz = vzip_u8(be, bo);
  vst1q_u8(r, vcombine_u8(rz.val[0], rz.val[1]));
  vst1q_u8(g, vcombine_u8(gz.val[0], gz.val[1]));
  vst1q_u8(b, vcombine_u8(bz.val[0], bz.val[1]));
}

}  // namespace

void yuyv_row_to_planes__neon(const std::uint8_t* yuyv, int width, const YuvCoefficients& c,
                              std::uint8_t* r, std::uint8_t* g, std::uint8_t* b) {
  const Coef k = make_coef(c);
  int x = 0;
  for (; x + 16 <= width; x += 16) {
    const uint8x8x4_t s = vld4_u8(yuyv + 2 * x);  // Y0s, Us, Y1s, Vs of eight pairs
    convert16(s.val[0], s.val[2], s.val[1], s.val[3], k, r + x, g + x, b + x);
  }
  if (x < width) yuyv_row_to_planes__scalar(yuyv + 2 * x, width - x, c, r + x, g + x, b + x);
}

void nv12_row_to_planes__neon(const std::uint8_t* y_row, const std::uint8_t* uv_row, int width,
                              const YuvCoefficients& c, std::uint8_t* r, std::uint8_t* g,
                              std::uint8_t* b) {
  const Coef k = make_coef(c);
  int x = 0;
  for (; x + 16 <= width; x += 16) {
    const uint8x8x2_t y = vld2_u8(y_row + x);    // even and odd pixels
    const uint8x8x2_t uv = vld2_u8(uv_row + x);  // U and V of their eight pairs
    convert16(y.val[0], y.val[1], uv.val[0], uv.val[1], k, r + x, g + x, b + x);
  }
  if (x < width) {
    nv12_row_to_planes__scalar(y_row + x, uv_row + x, width - x, c, r + x, g + x, b + x);
  }
}

}  // namespace panonav::vision
#endif  // __aarch64__
