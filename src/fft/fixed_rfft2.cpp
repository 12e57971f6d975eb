// SPDX-License-Identifier: Apache-2.0
// The fixed-point counterpart of rfft2.cpp: the same passes (rows by a half-length complex
// FFT and the real/complex split, then columns; the inverse in reverse), the same gathering of
// channel blocks into lanes, with int32 data and int64 products. See fixed_rfft2.hpp for the
// scaling and rounding rules; tools/fredsnet/qfft.py is the same computation in numpy.
#include "fft/fixed_rfft2.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <string>
#include <utility>

#include "fft/span_carver.hpp"

namespace panonav::fft {
namespace {

using detail::fixed_round_shift;
using detail::SpanCarver;

constexpr int kLaneBudget = 64;

// Integer arithmetic gives the same bits on every ISA, so the butterflies are compiled for
// AVX-512 and AVX2 too and the loader picks one (GCC function multiversioning).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define PANONAV_FIXED_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define PANONAV_FIXED_CLONES
#endif
constexpr int kMaxStages = 16;
constexpr int kTw = FixedRfft2Plan::kTwiddleBits;

struct Stage {
  int radix = 1;
  int m = 1;
  int stride = 1;
  int log2_radix = 0;
  // m * (radix - 1) Q30 twiddles exp(-2 pi i p t / (radix m)), indexed [p][t - 1].
  const std::int32_t* tw_re = nullptr;
  const std::int32_t* tw_im = nullptr;
};

struct Fft {
  int n = 0;
  int num_stages = 0;
  Stage stages[kMaxStages];
};

struct PlanState {
  int h = 0;
  int w = 0;
  int half = 0;
  int f = 0;
  Fft col;
  Fft row;
  const std::int32_t* split_re = nullptr;  // W/2 + 1 roots exp(-2 pi i k / W)
  const std::int32_t* split_im = nullptr;
};

struct Split {
  std::int32_t* re;
  std::int32_t* im;
};

bool is_pow2(int n) {
  return n >= 1 && (n & (n - 1)) == 0;
}

bool build_fft(int n, SpanCarver& carver, Fft& fft) {
  fft = Fft{};
  fft.n = n;
  int remaining = n;
  int stride = 1;
  while (remaining > 1) {
    if (fft.num_stages == kMaxStages) return false;
    Stage& st = fft.stages[fft.num_stages++];
    st.radix = remaining % 4 == 0 ? 4 : 2;
    st.log2_radix = st.radix == 4 ? 2 : 1;
    st.m = remaining / st.radix;
    st.stride = stride;
    const std::size_t count = static_cast<std::size_t>(st.m) * (st.radix - 1);
    std::int32_t* re = carver.take<std::int32_t>(count);
    std::int32_t* im = carver.take<std::int32_t>(count);
    if (carver.overflowed()) return false;
    if (!carver.measuring()) {
      for (int p = 0; p < st.m; ++p) {
        for (int t = 1; t < st.radix; ++t) {
          const std::size_t at = static_cast<std::size_t>(p) * (st.radix - 1) + (t - 1);
          detail::fixed_unit_root(static_cast<std::int64_t>(p) * t, remaining, re[at], im[at]);
        }
      }
    }
    st.tw_re = re;
    st.tw_im = im;
    stride *= st.radix;
    remaining = st.m;
  }
  return true;
}

PlanState* lay_out(int h, int w, SpanCarver& carver) {
  PlanState* placed = carver.take<PlanState>(1);
  PlanState measured;
  PlanState& st = placed != nullptr ? *new (placed) PlanState{} : measured;
  st.h = h;
  st.w = w;
  st.half = w / 2;
  st.f = FixedRfft2Plan::frac_bits_for(h, w);
  if (!build_fft(h, carver, st.col)) return nullptr;
  if (!build_fft(st.half, carver, st.row)) return nullptr;
  const std::size_t bins = static_cast<std::size_t>(st.half) + 1;
  std::int32_t* re = carver.take<std::int32_t>(bins);
  std::int32_t* im = carver.take<std::int32_t>(bins);
  if (carver.measuring() || carver.overflowed()) return nullptr;
  for (std::size_t k = 0; k < bins; ++k) {
    detail::fixed_unit_root(static_cast<std::int64_t>(k), w, re[k], im[k]);
  }
  st.split_re = re;
  st.split_im = im;
  return placed;
}

std::size_t lanes_bound(int channels, int count) {
  return static_cast<std::size_t>(
      std::min<long long>(kLaneBudget, static_cast<long long>(channels) * count));
}

struct Scratch {
  Split a;
  Split b;
};

Scratch carve_scratch(SpanCarver& carver, int h, int w, int channels) {
  const int half = w / 2;
  const std::size_t n = std::max(static_cast<std::size_t>(h) * lanes_bound(channels, half + 1),
                                 static_cast<std::size_t>(half) * lanes_bound(channels, h));
  Scratch s;
  s.a.re = carver.take<std::int32_t>(n);
  s.a.im = carver.take<std::int32_t>(n);
  s.b.re = carver.take<std::int32_t>(n);
  s.b.im = carver.take<std::int32_t>(n);
  return s;
}

[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "panonav fixed rfft2: %s\n", what);
  std::abort();
}

// One Stockham DIF stage: y[(p r + t) stride + s] = round(tw(p t) * sum_j x[(j m + p) stride
// + s] w_r^(j t) / 2^shift), shift = 30 (forward) or 30 + log2 r (inverse, which also uses the
// conjugate roots). Butterfly sums are exact in int32 (the plan's bounds), products in int64.
// Where the twiddle is exactly 1 (leg 0, and every leg of butterfly 0) the product is skipped:
// round(v * 2^30 / 2^shift) is v itself (forward) or round(v / r) (inverse), the same bits.

// One output leg: v times the twiddle (kTwiddle) or times 1, rounded by `shift`.
template <bool kInverse, bool kTwiddle>
inline void leg(std::int64_t vr, std::int64_t vi, std::int64_t wr, std::int64_t wi, int shift,
                int log2_radix, std::int32_t& yr, std::int32_t& yi) {
  if constexpr (kTwiddle) {
    yr = static_cast<std::int32_t>(fixed_round_shift(vr * wr - vi * wi, shift));
    yi = static_cast<std::int32_t>(fixed_round_shift(vr * wi + vi * wr, shift));
  } else if constexpr (kInverse) {
    yr = static_cast<std::int32_t>(fixed_round_shift(vr, log2_radix));
    yi = static_cast<std::int32_t>(fixed_round_shift(vi, log2_radix));
  } else {
    (void)shift;
    (void)log2_radix;
    yr = static_cast<std::int32_t>(vr);
    yi = static_cast<std::int32_t>(vi);
  }
}

template <bool kInverse, bool kTwiddle>
PANONAV_FIXED_CLONES void radix2(std::size_t sl, std::size_t ms, const std::int32_t* __restrict xr,
                                 const std::int32_t* __restrict xi, std::int32_t* __restrict y0r,
                                 std::int32_t* __restrict y0i, std::int32_t* __restrict y1r,
                                 std::int32_t* __restrict y1i, std::int64_t wr, std::int64_t wi,
                                 int shift) {
  for (std::size_t i = 0; i < sl; ++i) {
    const std::int64_t ar = xr[i], ai = xi[i], br = xr[i + ms], bi = xi[i + ms];
    leg<kInverse, false>(ar + br, ai + bi, 0, 0, shift, 1, y0r[i], y0i[i]);
    leg<kInverse, kTwiddle>(ar - br, ai - bi, wr, wi, shift, 1, y1r[i], y1i[i]);
  }
}

template <bool kInverse, bool kTwiddle>
PANONAV_FIXED_CLONES void radix4(std::size_t sl, std::size_t ms, const std::int32_t* __restrict xr,
                                 const std::int32_t* __restrict xi, std::int32_t* __restrict y0r,
                                 std::int32_t* __restrict y0i, std::int32_t* __restrict y1r,
                                 std::int32_t* __restrict y1i, std::int32_t* __restrict y2r,
                                 std::int32_t* __restrict y2i, std::int32_t* __restrict y3r,
                                 std::int32_t* __restrict y3i, const std::int64_t* wr,
                                 const std::int64_t* wi, int shift) {
  const std::int64_t w1r = wr[1], w1i = wi[1], w2r = wr[2], w2i = wi[2], w3r = wr[3], w3i = wi[3];
  for (std::size_t i = 0; i < sl; ++i) {
    const std::int64_t a0r = xr[i], a0i = xi[i];
    const std::int64_t a1r = xr[i + ms], a1i = xi[i + ms];
    const std::int64_t a2r = xr[i + 2 * ms], a2i = xi[i + 2 * ms];
    const std::int64_t a3r = xr[i + 3 * ms], a3i = xi[i + 3 * ms];
    const std::int64_t t0r = a0r + a2r, t0i = a0i + a2i;
    const std::int64_t t1r = a0r - a2r, t1i = a0i - a2i;
    const std::int64_t t2r = a1r + a3r, t2i = a1i + a3i;
    const std::int64_t t3r = a1r - a3r, t3i = a1i - a3i;
    // Forward w_4 = -i: leg 1 = t1 - i t3, leg 3 = t1 + i t3; the inverse swaps them.
    const std::int64_t fr = t1r + t3i, fi = t1i - t3r;
    const std::int64_t gr = t1r - t3i, gi = t1i + t3r;
    leg<kInverse, false>(t0r + t2r, t0i + t2i, 0, 0, shift, 2, y0r[i], y0i[i]);
    leg<kInverse, kTwiddle>(kInverse ? gr : fr, kInverse ? gi : fi, w1r, w1i, shift, 2, y1r[i],
                            y1i[i]);
    leg<kInverse, kTwiddle>(t0r - t2r, t0i - t2i, w2r, w2i, shift, 2, y2r[i], y2i[i]);
    leg<kInverse, kTwiddle>(kInverse ? fr : gr, kInverse ? fi : gi, w3r, w3i, shift, 2, y3r[i],
                            y3i[i]);
  }
}

template <bool kInverse>
void run_stage(const Stage& st, std::size_t lanes, Split x, Split y) {
  const std::size_t sl = static_cast<std::size_t>(st.stride) * lanes;
  const std::size_t ms = static_cast<std::size_t>(st.m) * sl;
  const int shift = kTw + (kInverse ? st.log2_radix : 0);
  const std::size_t r = static_cast<std::size_t>(st.radix);
  for (int p = 0; p < st.m; ++p) {
    const std::size_t pu = static_cast<std::size_t>(p);
    const std::int32_t* xr = x.re + pu * sl;
    const std::int32_t* xi = x.im + pu * sl;
    std::int32_t* yr = y.re + r * pu * sl;
    std::int32_t* yi = y.im + r * pu * sl;
    std::int64_t wr[4] = {std::int64_t{1} << kTw, 0, 0, 0};
    std::int64_t wi[4] = {0, 0, 0, 0};
    for (int t = 1; t < st.radix; ++t) {
      wr[t] = st.tw_re[pu * (r - 1) + (t - 1)];
      wi[t] = kInverse ? -static_cast<std::int64_t>(st.tw_im[pu * (r - 1) + (t - 1)])
                       : st.tw_im[pu * (r - 1) + (t - 1)];
    }
    if (st.radix == 2) {
      if (p == 0) {
        radix2<kInverse, false>(sl, ms, xr, xi, yr, yi, yr + sl, yi + sl, 0, 0, shift);
      } else {
        radix2<kInverse, true>(sl, ms, xr, xi, yr, yi, yr + sl, yi + sl, wr[1], wi[1], shift);
      }
      continue;
    }
    if (p == 0) {
      radix4<kInverse, false>(sl, ms, xr, xi, yr, yi, yr + sl, yi + sl, yr + 2 * sl, yi + 2 * sl,
                              yr + 3 * sl, yi + 3 * sl, wr, wi, shift);
    } else {
      radix4<kInverse, true>(sl, ms, xr, xi, yr, yi, yr + sl, yi + sl, yr + 2 * sl, yi + 2 * sl,
                             yr + 3 * sl, yi + 3 * sl, wr, wi, shift);
    }
  }
}

template <bool kInverse>
Split run_fft(const Fft& fft, std::size_t lanes, Split a, Split b) {
  for (int s = 0; s < fft.num_stages; ++s) {
    run_stage<kInverse>(fft.stages[s], lanes, a, b);
    std::swap(a, b);
  }
  return a;
}

inline std::size_t pixel(int y, int x, int width, std::size_t stride) {
  return (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
          static_cast<std::size_t>(x)) *
         stride;
}

void forward_rows(const PlanState& st, const std::int8_t* in, std::size_t ips, std::int32_t zp,
                  std::int32_t* out, std::size_t ops, int c0, int cb, const Scratch& s) {
  const int half = st.half;
  const int bins = half + 1;
  const int group = std::min(st.h, std::max(1, kLaneBudget / cb));
  const std::int32_t scale = std::int32_t{1} << st.f;
  for (int r0 = 0; r0 < st.h; r0 += group) {
    const int rows = std::min(group, st.h - r0);
    const std::size_t lanes = static_cast<std::size_t>(rows) * static_cast<std::size_t>(cb);
    for (int n = 0; n < half; ++n) {
      for (int r = 0; r < rows; ++r) {
        const std::int8_t* px = in + pixel(r0 + r, 2 * n, st.w, ips) + c0;
        const std::size_t at =
            static_cast<std::size_t>(n) * lanes + static_cast<std::size_t>(r) * cb;
        for (int c = 0; c < cb; ++c) {
          s.a.re[at + c] = (static_cast<std::int32_t>(px[c]) - zp) * scale;
          s.a.im[at + c] = (static_cast<std::int32_t>(px[c + ips]) - zp) * scale;
        }
      }
    }
    const Split z = run_fft<false>(st.row, lanes, s.a, s.b);
    for (int k = 0; k < bins; ++k) {
      const std::size_t ka = static_cast<std::size_t>(k % half) * lanes;
      const std::size_t kb = static_cast<std::size_t>((half - k) % half) * lanes;
      const std::int64_t wr = st.split_re[k];
      const std::int64_t wi = st.split_im[k];
      for (int r = 0; r < rows; ++r) {
        const std::size_t l0 = static_cast<std::size_t>(r) * cb;
        std::int32_t* o = out + pixel(r0 + r, k, 2 * bins, ops) + c0;
        std::int32_t* oi = o + static_cast<std::size_t>(bins) * ops;
        for (int c = 0; c < cb; ++c) {
          const std::int64_t ar = z.re[ka + l0 + c], ai = z.im[ka + l0 + c];
          const std::int64_t br = z.re[kb + l0 + c], bi = z.im[kb + l0 + c];
          const std::int64_t er = ar + br, ei = ai - bi;
          const std::int64_t orr = ai + bi, od = br - ar;
          o[c] = static_cast<std::int32_t>(
              fixed_round_shift(er * (std::int64_t{1} << kTw) + wr * orr - wi * od, kTw + 1));
          oi[c] = static_cast<std::int32_t>(
              fixed_round_shift(ei * (std::int64_t{1} << kTw) + wr * od + wi * orr, kTw + 1));
        }
      }
    }
  }
}

// Column transforms over H of spectrum columns [0, Wf): forward in place on `out`, or the
// inverse from `in` into the packed rows of `out` (pixel 0 = Re Y0, 1 = Re Y[W/2], 2k and
// 2k+1 = Y[k]).
template <bool kInverse>
void columns(const PlanState& st, const std::int32_t* in, std::size_t ips, std::int32_t* out,
             std::size_t ops, int c0, int cb, const Scratch& s) {
  const int half = st.half;
  const int bins = half + 1;
  const int group = std::min(bins, std::max(1, kLaneBudget / cb));
  for (int k0 = 0; k0 < bins; k0 += group) {
    const int cols = std::min(group, bins - k0);
    const std::size_t lanes = static_cast<std::size_t>(cols) * static_cast<std::size_t>(cb);
    for (int y = 0; y < st.h; ++y) {
      for (int j = 0; j < cols; ++j) {
        const std::int32_t* px = in + pixel(y, k0 + j, 2 * bins, ips) + c0;
        const std::int32_t* pxi = px + static_cast<std::size_t>(bins) * ips;
        const std::size_t at =
            static_cast<std::size_t>(y) * lanes + static_cast<std::size_t>(j) * cb;
        std::copy(px, px + cb, s.a.re + at);
        std::copy(pxi, pxi + cb, s.a.im + at);
      }
    }
    const Split f = run_fft<kInverse>(st.col, lanes, s.a, s.b);
    for (int y = 0; y < st.h; ++y) {
      for (int j = 0; j < cols; ++j) {
        const int k = k0 + j;
        const std::size_t at =
            static_cast<std::size_t>(y) * lanes + static_cast<std::size_t>(j) * cb;
        if constexpr (kInverse) {
          if (k == 0 || k == half) {
            std::copy(f.re + at, f.re + at + cb, out + pixel(y, k == 0 ? 0 : 1, st.w, ops) + c0);
          } else {
            std::copy(f.re + at, f.re + at + cb, out + pixel(y, 2 * k, st.w, ops) + c0);
            std::copy(f.im + at, f.im + at + cb, out + pixel(y, 2 * k + 1, st.w, ops) + c0);
          }
        } else {
          std::int32_t* px = out + pixel(y, k, 2 * bins, ops) + c0;
          std::copy(f.re + at, f.re + at + cb, px);
          std::copy(f.im + at, f.im + at + cb, px + static_cast<std::size_t>(bins) * ops);
        }
      }
    }
  }
}

// Complex-to-real over W of the packed rows of `out`, in place: Z[k] = (X[k] + conj X[N-k] +
// i conj(w) (X[k] - conj X[N-k])) / 2, then the inverse N-point FFT (divided by N).
void inverse_rows(const PlanState& st, std::int32_t* out, std::size_t ops, int c0, int cb,
                  const Scratch& s) {
  const int half = st.half;
  const int group = std::min(st.h, std::max(1, kLaneBudget / cb));
  for (int r0 = 0; r0 < st.h; r0 += group) {
    const int rows = std::min(group, st.h - r0);
    const std::size_t lanes = static_cast<std::size_t>(rows) * static_cast<std::size_t>(cb);
    for (int r = 0; r < rows; ++r) {
      const std::size_t l0 = static_cast<std::size_t>(r) * cb;
      const std::int32_t* row = out + pixel(r0 + r, 0, st.w, ops) + c0;
      for (int c = 0; c < cb; ++c) {
        const std::int64_t x0 = row[c], xn = row[ops + c];
        s.a.re[l0 + c] = static_cast<std::int32_t>(fixed_round_shift(x0 + xn, 1));
        s.a.im[l0 + c] = static_cast<std::int32_t>(fixed_round_shift(x0 - xn, 1));
      }
      for (int k = 1; k < half; ++k) {
        const std::size_t at = static_cast<std::size_t>(k) * lanes + l0;
        const std::int32_t* xk = row + static_cast<std::size_t>(2 * k) * ops;
        const std::int32_t* xb = row + static_cast<std::size_t>(2 * (half - k)) * ops;
        const std::int64_t wr = st.split_re[k];
        const std::int64_t wi = st.split_im[k];
        for (int c = 0; c < cb; ++c) {
          const std::int64_t sr = std::int64_t{xk[c]} + xb[c];
          const std::int64_t si = std::int64_t{xk[ops + c]} - xb[ops + c];
          const std::int64_t dr = std::int64_t{xk[c]} - xb[c];
          const std::int64_t di = std::int64_t{xk[ops + c]} + xb[ops + c];
          const std::int64_t tr = dr * wr + di * wi;
          const std::int64_t ti = di * wr - dr * wi;
          s.a.re[at + c] = static_cast<std::int32_t>(
              fixed_round_shift(sr * (std::int64_t{1} << kTw) - ti, kTw + 1));
          s.a.im[at + c] = static_cast<std::int32_t>(
              fixed_round_shift(si * (std::int64_t{1} << kTw) + tr, kTw + 1));
        }
      }
    }
    const Split z = run_fft<true>(st.row, lanes, s.a, s.b);
    for (int n = 0; n < half; ++n) {
      for (int r = 0; r < rows; ++r) {
        const std::size_t at =
            static_cast<std::size_t>(n) * lanes + static_cast<std::size_t>(r) * cb;
        std::int32_t* px = out + pixel(r0 + r, 2 * n, st.w, ops) + c0;
        std::copy(z.re + at, z.re + at + cb, px);
        std::copy(z.im + at, z.im + at + cb, px + ops);
      }
    }
  }
}

const PlanState& checked_state(const void* state) {
  if (state == nullptr) fail("forward/inverse on a plan without a successful init()");
  return *static_cast<const PlanState*>(state);
}

Scratch checked_scratch(std::span<std::byte> scratch, const PlanState& st, int channels) {
  SpanCarver carver(scratch);
  Scratch s = carve_scratch(carver, st.h, st.w, channels);
  if (carver.overflowed()) fail("scratch smaller than scratch_bytes()");
  return s;
}

}  // namespace

namespace detail {

void fixed_unit_root(std::int64_t k, std::int64_t n, std::int32_t& re, std::int32_t& im) {
  k %= n;
  if (k < 0) k += n;
  constexpr std::int32_t kOne = std::int32_t{1} << kTw;
  if ((4 * k) % n == 0) {
    static constexpr std::int32_t kRe[4] = {kOne, 0, -kOne, 0};
    static constexpr std::int32_t kIm[4] = {0, -kOne, 0, kOne};
    re = kRe[4 * k / n];
    im = kIm[4 * k / n];
    return;
  }
  constexpr double kTwoPi = 6.283185307179586476925286766559;
  const double angle = -kTwoPi * static_cast<double>(k) / static_cast<double>(n);
  // std::round is half away from zero; |value| < 2^30, exact in double.
  re = static_cast<std::int32_t>(std::round(std::cos(angle) * static_cast<double>(kOne)));
  im = static_cast<std::int32_t>(std::round(std::sin(angle) * static_cast<double>(kOne)));
}

}  // namespace detail

int FixedRfft2Plan::frac_bits_for(int h, int w) {
  if (!is_pow2(h) || !is_pow2(w) || w < 2) return -1;
  const long long budget = 1LL << 30;
  const long long base = static_cast<long long>(h) * w * 255;
  if (base > budget) return -1;
  int f = 0;
  while ((base << (f + 1)) <= budget) ++f;
  return f;
}

std::size_t FixedRfft2Plan::persistent_bytes(int h, int w) {
  if (frac_bits_for(h, w) < 0) return 0;
  SpanCarver carver;
  lay_out(h, w, carver);
  return carver.used();
}

std::size_t FixedRfft2Plan::scratch_bytes(int h, int w, int channels) {
  if (frac_bits_for(h, w) < 0 || channels < 1) return 0;
  SpanCarver carver;
  carve_scratch(carver, h, w, channels);
  return carver.used();
}

Status FixedRfft2Plan::init(int h, int w, std::span<std::byte> persistent) {
  if (frac_bits_for(h, w) < 0) {
    return invalid_argument(
        "fixed rfft2: H and W must be powers of two with W >= 2 and H*W <= "
        "2^22, got H=" +
        std::to_string(h) + " W=" + std::to_string(w));
  }
  const std::size_t need = persistent_bytes(h, w);
  if (persistent.size() < need) {
    return resource_exhausted("fixed rfft2: persistent storage of " +
                              std::to_string(persistent.size()) + " bytes, needs " +
                              std::to_string(need));
  }
  if (!detail::is_aligned(persistent.data())) {
    return invalid_argument("fixed rfft2: persistent storage must be 64-byte aligned");
  }
  SpanCarver carver(persistent);
  const PlanState* st = lay_out(h, w, carver);
  if (st == nullptr) return internal_error("fixed rfft2: plan layout does not fit its own size");
  h_ = h;
  w_ = w;
  f_ = st->f;
  state_ = st;
  return Status::ok();
}

void FixedRfft2Plan::forward(const std::int8_t* in, std::size_t in_pixel_stride,
                             std::int32_t zero_point, std::int32_t* out,
                             std::size_t out_pixel_stride, int c_begin, int c_end,
                             std::span<std::byte> scratch) const {
  if (c_end <= c_begin) return;
  const PlanState& st = checked_state(state_);
  const Scratch s = checked_scratch(scratch, st, c_end - c_begin);
  for (int c0 = c_begin; c0 < c_end; c0 += kLaneBudget) {
    const int cb = std::min(kLaneBudget, c_end - c0);
    forward_rows(st, in, in_pixel_stride, zero_point, out, out_pixel_stride, c0, cb, s);
    if (st.h > 1) {
      columns<false>(st, out, out_pixel_stride, out, out_pixel_stride, c0, cb, s);
    }
  }
}

void FixedRfft2Plan::inverse(const std::int32_t* in, std::size_t in_pixel_stride, std::int32_t* out,
                             std::size_t out_pixel_stride, int c_begin, int c_end,
                             std::span<std::byte> scratch) const {
  if (c_end <= c_begin) return;
  const PlanState& st = checked_state(state_);
  const Scratch s = checked_scratch(scratch, st, c_end - c_begin);
  for (int c0 = c_begin; c0 < c_end; c0 += kLaneBudget) {
    const int cb = std::min(kLaneBudget, c_end - c0);
    columns<true>(st, in, in_pixel_stride, out, out_pixel_stride, c0, cb, s);
    inverse_rows(st, out, out_pixel_stride, c0, cb, s);
  }
}

}  // namespace panonav::fft
