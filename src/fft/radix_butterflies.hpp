// SPDX-License-Identifier: Apache-2.0
// One Stockham butterfly group per call: leg j of the input starts j * ms floats after x, and
// every leg runs over the same sl contiguous floats (the stride's worth of elements times the
// lanes). Each output leg gets its own restrict-qualified pointer: with one base and runtime
// offsets the compiler cannot prove the legs disjoint and either gives up on vectorising
// (radix 4 and 5 need more run-time alias checks than GCC allows) or adds checks per call.
// With kTwiddle false (butterfly 0 of every group, where all twiddles are 1) the multiply is
// skipped.
#pragma once

#include <cstddef>

namespace panonav::fft::detail {

// The twiddles of legs 1 .. kLegs of one butterfly (all 1 when !kTwiddle, and then unread).
template <bool kTwiddle, int kLegs>
struct LegTwiddles {
  float re[kLegs] = {};
  float im[kLegs] = {};
  LegTwiddles(const float* tw_re, const float* tw_im) {
    for (int t = 0; t < kLegs; ++t) {
      re[t] = kTwiddle ? tw_re[t] : 1.0f;
      im[t] = kTwiddle ? tw_im[t] : 0.0f;
    }
  }
};

// y = v times leg t's twiddle, or v itself where every twiddle is 1.
template <bool kTwiddle, int kLegs>
inline void store_leg(const LegTwiddles<kTwiddle, kLegs>& w, int t, float vr, float vi, float& yr,
                      float& yi) {
  if constexpr (kTwiddle) {
    yr = vr * w.re[t] - vi * w.im[t];
    yi = vr * w.im[t] + vi * w.re[t];
  } else {
    yr = vr;
    yi = vi;
  }
}

template <bool kTwiddle>
inline void radix2_group(std::size_t sl, std::size_t ms, const float* __restrict xr,
                         const float* __restrict xi, float* __restrict y0r, float* __restrict y0i,
                         float* __restrict y1r, float* __restrict y1i, const float* tw_re,
                         const float* tw_im) {
  const LegTwiddles<kTwiddle, 1> w(tw_re, tw_im);
  for (std::size_t i = 0; i < sl; ++i) {
    const float a0r = xr[i], a0i = xi[i];
    const float a1r = xr[i + ms], a1i = xi[i + ms];
    y0r[i] = a0r + a1r;
    y0i[i] = a0i + a1i;
    store_leg(w, 0, a0r - a1r, a0i - a1i, y1r[i], y1i[i]);
  }
}

template <bool kTwiddle>
inline void radix3_group(std::size_t sl, std::size_t ms, const float* __restrict xr,
                         const float* __restrict xi, float* __restrict y0r, float* __restrict y0i,
                         float* __restrict y1r, float* __restrict y1i, float* __restrict y2r,
                         float* __restrict y2i, const float* tw_re, const float* tw_im) {
  constexpr float kSin = static_cast<float>(0.86602540378443864676);  // sin(2 pi / 3)
  const LegTwiddles<kTwiddle, 2> w(tw_re, tw_im);
  for (std::size_t i = 0; i < sl; ++i) {
    const float a0r = xr[i], a0i = xi[i];
    const float a1r = xr[i + ms], a1i = xi[i + ms];
    const float a2r = xr[i + 2 * ms], a2i = xi[i + 2 * ms];
    const float tr = a1r + a2r, ti = a1i + a2i;
    const float dr = kSin * (a1r - a2r), di = kSin * (a1i - a2i);
    const float mr = a0r - 0.5f * tr, mi = a0i - 0.5f * ti;
    y0r[i] = a0r + tr;
    y0i[i] = a0i + ti;
    const float v1r = mr + di, v1i = mi - dr;
    const float v2r = mr - di, v2i = mi + dr;
    store_leg(w, 0, v1r, v1i, y1r[i], y1i[i]);
    store_leg(w, 1, v2r, v2i, y2r[i], y2i[i]);
  }
}

template <bool kTwiddle>
inline void radix4_group(std::size_t sl, std::size_t ms, const float* __restrict xr,
                         const float* __restrict xi, float* __restrict y0r, float* __restrict y0i,
                         float* __restrict y1r, float* __restrict y1i, float* __restrict y2r,
                         float* __restrict y2i, float* __restrict y3r, float* __restrict y3i,
                         const float* tw_re, const float* tw_im) {
  const LegTwiddles<kTwiddle, 3> w(tw_re, tw_im);
  for (std::size_t i = 0; i < sl; ++i) {
    const float a0r = xr[i], a0i = xi[i];
    const float a1r = xr[i + ms], a1i = xi[i + ms];
    const float a2r = xr[i + 2 * ms], a2i = xi[i + 2 * ms];
    const float a3r = xr[i + 3 * ms], a3i = xi[i + 3 * ms];
    const float t0r = a0r + a2r, t0i = a0i + a2i;
    const float t1r = a0r - a2r, t1i = a0i - a2i;
    const float t2r = a1r + a3r, t2i = a1i + a3i;
    const float t3r = a1r - a3r, t3i = a1i - a3i;
    y0r[i] = t0r + t2r;
    y0i[i] = t0i + t2i;
    // y1 = t1 - i t3, y3 = t1 + i t3.
    const float v1r = t1r + t3i, v1i = t1i - t3r;
    const float v2r = t0r - t2r, v2i = t0i - t2i;
    const float v3r = t1r - t3i, v3i = t1i + t3r;
    store_leg(w, 0, v1r, v1i, y1r[i], y1i[i]);
    store_leg(w, 1, v2r, v2i, y2r[i], y2i[i]);
    store_leg(w, 2, v3r, v3i, y3r[i], y3i[i]);
  }
}

template <bool kTwiddle>
inline void radix5_group(std::size_t sl, std::size_t ms, const float* __restrict xr,
                         const float* __restrict xi, float* __restrict y0r, float* __restrict y0i,
                         float* __restrict y1r, float* __restrict y1i, float* __restrict y2r,
                         float* __restrict y2i, float* __restrict y3r, float* __restrict y3i,
                         float* __restrict y4r, float* __restrict y4i, const float* tw_re,
                         const float* tw_im) {
  constexpr float kC1 = static_cast<float>(0.30901699437494742410);   // cos(2 pi / 5)
  constexpr float kC2 = static_cast<float>(-0.80901699437494742410);  // cos(4 pi / 5)
  constexpr float kS1 = static_cast<float>(0.95105651629515357212);   // sin(2 pi / 5)
  constexpr float kS2 = static_cast<float>(0.58778525229247312917);   // sin(4 pi / 5)
  const LegTwiddles<kTwiddle, 4> w(tw_re, tw_im);
  for (std::size_t i = 0; i < sl; ++i) {
    const float a0r = xr[i], a0i = xi[i];
    const float a1r = xr[i + ms], a1i = xi[i + ms];
    const float a2r = xr[i + 2 * ms], a2i = xi[i + 2 * ms];
    const float a3r = xr[i + 3 * ms], a3i = xi[i + 3 * ms];
    const float a4r = xr[i + 4 * ms], a4i = xi[i + 4 * ms];
    const float b1r = a1r + a4r, b1i = a1i + a4i;
    const float b2r = a2r + a3r, b2i = a2i + a3i;
    const float d1r = a1r - a4r, d1i = a1i - a4i;
    const float d2r = a2r - a3r, d2i = a2i - a3i;
    y0r[i] = a0r + b1r + b2r;
    y0i[i] = a0i + b1i + b2i;
    // y1,4 = A1 -+ i B1 and y2,3 = A2 -+ i B2 (conjugate-symmetric rows of the DFT matrix).
    const float p1r = a0r + kC1 * b1r + kC2 * b2r, p1i = a0i + kC1 * b1i + kC2 * b2i;
    const float q1r = kS1 * d1r + kS2 * d2r, q1i = kS1 * d1i + kS2 * d2i;
    const float p2r = a0r + kC2 * b1r + kC1 * b2r, p2i = a0i + kC2 * b1i + kC1 * b2i;
    const float q2r = kS2 * d1r - kS1 * d2r, q2i = kS2 * d1i - kS1 * d2i;
    const float v1r = p1r + q1i, v1i = p1i - q1r;
    const float v2r = p2r + q2i, v2i = p2i - q2r;
    const float v3r = p2r - q2i, v3i = p2i + q2r;
    const float v4r = p1r - q1i, v4i = p1i + q1r;
    store_leg(w, 0, v1r, v1i, y1r[i], y1i[i]);
    store_leg(w, 1, v2r, v2i, y2r[i], y2i[i]);
    store_leg(w, 2, v3r, v3i, y3r[i], y3i[i]);
    store_leg(w, 3, v4r, v4i, y4r[i], y4i[i]);
  }
}

// out = in, the first term of a direct-DFT output.
inline void leg_copy(std::size_t sl, const float* __restrict inr, const float* __restrict ini,
                     float* __restrict outr, float* __restrict outi) {
  for (std::size_t i = 0; i < sl; ++i) {
    outr[i] = inr[i];
    outi[i] = ini[i];
  }
}

// out += in * (cr + i ci).
inline void leg_accumulate(std::size_t sl, const float* __restrict inr, const float* __restrict ini,
                           float cr, float ci, float* __restrict outr, float* __restrict outi) {
  for (std::size_t i = 0; i < sl; ++i) {
    outr[i] += inr[i] * cr - ini[i] * ci;
    outi[i] += inr[i] * ci + ini[i] * cr;
  }
}

// out *= (wr + i wi).
inline void leg_rotate(std::size_t sl, float wr, float wi, float* __restrict outr,
                       float* __restrict outi) {
  for (std::size_t i = 0; i < sl; ++i) {
    const float vr = outr[i], vi = outi[i];
    outr[i] = vr * wr - vi * wi;
    outi[i] = vr * wi + vi * wr;
  }
}

// Any radix r by its r x r DFT matrix (r multiplies per output). Meant for the odd primes
// above 5, which the network's sizes never produce but which "any H" has to cover. Output t
// starts t * sl floats after y.
inline void generic_group(int r, std::size_t sl, std::size_t ms, const float* xr, const float* xi,
                          float* yr, float* yi, const float* root_re, const float* root_im,
                          const float* tw_re, const float* tw_im) {
  for (int t = 0; t < r; ++t) {
    float* outr = yr + static_cast<std::size_t>(t) * sl;
    float* outi = yi + static_cast<std::size_t>(t) * sl;
    leg_copy(sl, xr, xi, outr, outi);
    for (int j = 1; j < r; ++j) {
      const int k = static_cast<int>((static_cast<long long>(j) * t) % r);
      const std::size_t off = static_cast<std::size_t>(j) * ms;
      leg_accumulate(sl, xr + off, xi + off, root_re[k], root_im[k], outr, outi);
    }
    if (t > 0 && tw_re != nullptr) leg_rotate(sl, tw_re[t - 1], tw_im[t - 1], outr, outi);
  }
}

}  // namespace panonav::fft::detail
