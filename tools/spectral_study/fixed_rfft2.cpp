// SPDX-License-Identifier: Apache-2.0
// The fixed-point counterpart of rfft2.cpp: the same passes (rows by a half-length complex
// FFT and the real/complex split, then columns; the inverse in reverse), the same gathering of
// channel blocks into lanes, with int32 data and int64 products. See fixed_rfft2.hpp for the
// scaling and rounding rules; tools/fredsnet/qfft.py is the same computation in numpy.
#include "spectral_study/fixed_rfft2.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "fft/rfft2_blocks.hpp"
#include "fft/span_carver.hpp"
#include "kernels/dispatch.hpp"

namespace panonav::fft {
namespace {

using detail::fixed_round_shift;
using detail::kLaneBudget;
using detail::pixel;
using detail::SpanCarver;

constexpr const char* kPlanName = "fixed rfft2";

// Integer arithmetic gives the same bits on every ISA, so the butterflies and the real/complex
// split are also compiled for AVX2 and for AVX-512 (with DQ's 64-bit multiply, which
// kernels::Isa::kAvx512 includes), and init() picks a build with the process's kernels::Isa,
// so that PANONAV_ISA decides here as it does for the kernels.
#if defined(__x86_64__) && defined(__GNUC__)
#define PANONAV_FIXED_X86_VARIANTS 1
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

struct Split {
  std::int32_t* re;
  std::int32_t* im;
};

// The forward and inverse stage loops of one ISA's build (see the end of the stage code).
using SplitFn = void (*)(int, const std::int32_t*, const std::int32_t*, const std::int32_t*,
                         const std::int32_t*, std::int64_t, std::int64_t, std::int32_t*,
                         std::int32_t*);
struct FftRunners {
  Split (*forward)(const Fft&, std::size_t, Split, Split) = nullptr;
  Split (*inverse)(const Fft&, std::size_t, Split, Split) = nullptr;
  SplitFn split_forward = nullptr;
  SplitFn split_inverse = nullptr;
};

FftRunners runners_for(kernels::Isa isa);

using Scratch = detail::SplitScratch<Split>;

struct PlanState {
  int h = 0;
  int w = 0;
  int half = 0;
  int f = 0;
  Fft col;
  Fft row;
  const std::int32_t* split_re = nullptr;  // W/2 + 1 roots exp(-2 pi i k / W)
  FftRunners run{};
  const std::int32_t* split_im = nullptr;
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
  PlanState* st = detail::lay_out_plan<PlanState, std::int32_t>(h, w, carver, build_fft,
                                                                detail::fixed_unit_root);
  if (st != nullptr) {
    st->f = FixedRfft2Plan::frac_bits_for(h, w);
    st->run = runners_for(kernels::selected_isa_or_scalar());
  }
  return st;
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
inline __attribute__((always_inline)) void radix2_body(
    std::size_t sl, std::size_t ms, const std::int32_t* __restrict xr,
    const std::int32_t* __restrict xi, std::int32_t* __restrict y0r, std::int32_t* __restrict y0i,
    std::int32_t* __restrict y1r, std::int32_t* __restrict y1i, std::int64_t wr, std::int64_t wi,
    int shift) {
  for (std::size_t i = 0; i < sl; ++i) {
    const std::int64_t ar = xr[i], ai = xi[i], br = xr[i + ms], bi = xi[i + ms];
    leg<kInverse, false>(ar + br, ai + bi, 0, 0, shift, 1, y0r[i], y0i[i]);
    leg<kInverse, kTwiddle>(ar - br, ai - bi, wr, wi, shift, 1, y1r[i], y1i[i]);
  }
}

template <bool kInverse, bool kTwiddle>
inline __attribute__((always_inline)) void radix4_body(
    std::size_t sl, std::size_t ms, const std::int32_t* __restrict xr,
    const std::int32_t* __restrict xi, std::int32_t* __restrict y0r, std::int32_t* __restrict y0i,
    std::int32_t* __restrict y1r, std::int32_t* __restrict y1i, std::int32_t* __restrict y2r,
    std::int32_t* __restrict y2i, std::int32_t* __restrict y3r, std::int32_t* __restrict y3i,
    const std::int64_t* wr, const std::int64_t* wi, int shift) {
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

// The real/complex split of one bin for n lanes. Forward, from bins k (a) and W/2 - k (b) of the
// half-length transform: Y = round((E * 2^30 + w O) / 2^31), E and O their even and odd parts.
// Inverse, from bins k (a) and W/2 - k (b) of a packed row: Z = (X[k] + conj X[W/2-k] +
// i conj(w) (X[k] - conj X[W/2-k])) / 2, into the lanes y of the row FFT.
template <bool kInverse>
inline __attribute__((always_inline)) void split_body(
    int n, const std::int32_t* __restrict ar, const std::int32_t* __restrict ai,
    const std::int32_t* __restrict br, const std::int32_t* __restrict bi, std::int64_t wr,
    std::int64_t wi, std::int32_t* __restrict yr, std::int32_t* __restrict yi) {
  constexpr std::int64_t kOne = std::int64_t{1} << kTw;
  for (int c = 0; c < n; ++c) {
    if constexpr (kInverse) {
      const std::int64_t sr = std::int64_t{ar[c]} + br[c];
      const std::int64_t si = std::int64_t{ai[c]} - bi[c];
      const std::int64_t dr = std::int64_t{ar[c]} - br[c];
      const std::int64_t di = std::int64_t{ai[c]} + bi[c];
      const std::int64_t tr = dr * wr + di * wi;
      const std::int64_t ti = di * wr - dr * wi;
      yr[c] = static_cast<std::int32_t>(fixed_round_shift(sr * kOne - ti, kTw + 1));
      yi[c] = static_cast<std::int32_t>(fixed_round_shift(si * kOne + tr, kTw + 1));
    } else {
      const std::int64_t er = std::int64_t{ar[c]} + br[c], ei = std::int64_t{ai[c]} - bi[c];
      const std::int64_t orr = std::int64_t{ai[c]} + bi[c], od = std::int64_t{br[c]} - ar[c];
      yr[c] = static_cast<std::int32_t>(fixed_round_shift(er * kOne + wr * orr - wi * od, kTw + 1));
      yi[c] = static_cast<std::int32_t>(fixed_round_shift(ei * kOne + wr * od + wi * orr, kTw + 1));
    }
  }
}

// One build of the butterflies and the split per instruction set. Each is an out-of-line
// function of its own with the body above inlined into it: its restrict-qualified legs let the
// loops vectorise, which they do not inlined into callers whose legs share one base pointer.
#define PANONAV_FIXED_BUTTERFLIES(Name, attributes)                                                \
  struct Name {                                                                                    \
    template <bool kInverse, bool kTwiddle>                                                        \
    attributes __attribute__((noinline)) static void radix2(                                       \
        std::size_t sl, std::size_t ms, const std::int32_t* __restrict xr,                         \
        const std::int32_t* __restrict xi, std::int32_t* __restrict y0r,                           \
        std::int32_t* __restrict y0i, std::int32_t* __restrict y1r, std::int32_t* __restrict y1i,  \
        std::int64_t wr, std::int64_t wi, int shift) {                                             \
      radix2_body<kInverse, kTwiddle>(sl, ms, xr, xi, y0r, y0i, y1r, y1i, wr, wi, shift);          \
    }                                                                                              \
    template <bool kInverse, bool kTwiddle>                                                        \
    attributes __attribute__((noinline)) static void radix4(                                       \
        std::size_t sl, std::size_t ms, const std::int32_t* __restrict xr,                         \
        const std::int32_t* __restrict xi, std::int32_t* __restrict y0r,                           \
        std::int32_t* __restrict y0i, std::int32_t* __restrict y1r, std::int32_t* __restrict y1i,  \
        std::int32_t* __restrict y2r, std::int32_t* __restrict y2i, std::int32_t* __restrict y3r,  \
        std::int32_t* __restrict y3i, const std::int64_t* wr, const std::int64_t* wi, int shift) { \
      radix4_body<kInverse, kTwiddle>(sl, ms, xr, xi, y0r, y0i, y1r, y1i, y2r, y2i, y3r, y3i, wr,  \
                                      wi, shift);                                                  \
    }                                                                                              \
    template <bool kInverse>                                                                       \
    attributes __attribute__((noinline)) static void split(                                        \
        int n, const std::int32_t* __restrict ar, const std::int32_t* __restrict ai,               \
        const std::int32_t* __restrict br, const std::int32_t* __restrict bi, std::int64_t wr,     \
        std::int64_t wi, std::int32_t* __restrict yr, std::int32_t* __restrict yi) {               \
      split_body<kInverse>(n, ar, ai, br, bi, wr, wi, yr, yi);                                     \
    }                                                                                              \
  };

PANONAV_FIXED_BUTTERFLIES(PortableButterflies, )
#if defined(PANONAV_FIXED_X86_VARIANTS)
PANONAV_FIXED_BUTTERFLIES(Avx2Butterflies, __attribute__((target("avx2"))))
PANONAV_FIXED_BUTTERFLIES(Avx512Butterflies,
                          __attribute__((target("avx512f,avx512bw,avx512vl,avx512dq,avx2"))))
#endif
#undef PANONAV_FIXED_BUTTERFLIES

template <bool kInverse, class B>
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
        B::template radix2<kInverse, false>(sl, ms, xr, xi, yr, yi, yr + sl, yi + sl, 0, 0, shift);
      } else {
        B::template radix2<kInverse, true>(sl, ms, xr, xi, yr, yi, yr + sl, yi + sl, wr[1], wi[1],
                                           shift);
      }
      continue;
    }
    if (p == 0) {
      B::template radix4<kInverse, false>(sl, ms, xr, xi, yr, yi, yr + sl, yi + sl, yr + 2 * sl,
                                          yi + 2 * sl, yr + 3 * sl, yi + 3 * sl, wr, wi, shift);
    } else {
      B::template radix4<kInverse, true>(sl, ms, xr, xi, yr, yi, yr + sl, yi + sl, yr + 2 * sl,
                                         yi + 2 * sl, yr + 3 * sl, yi + 3 * sl, wr, wi, shift);
    }
  }
}

template <bool kInverse, class B>
Split run_fft(const Fft& fft, std::size_t lanes, Split a, Split b) {
  for (int s = 0; s < fft.num_stages; ++s) {
    run_stage<kInverse, B>(fft.stages[s], lanes, a, b);
    std::swap(a, b);
  }
  return a;
}

template <class B>
FftRunners runners() {
  return {run_fft<false, B>, run_fft<true, B>, B::template split<false>, B::template split<true>};
}

FftRunners runners_for(kernels::Isa isa) {
#if defined(PANONAV_FIXED_X86_VARIANTS)
  if (isa == kernels::Isa::kAvx512) return runners<Avx512Butterflies>();
  if (isa == kernels::Isa::kAvx2) return runners<Avx2Butterflies>();
#endif
  (void)isa;
  return runners<PortableButterflies>();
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
    const Split z = st.run.forward(st.row, lanes, s.a, s.b);
    for (int k = 0; k < bins; ++k) {
      const std::size_t ka = static_cast<std::size_t>(k % half) * lanes;
      const std::size_t kb = static_cast<std::size_t>((half - k) % half) * lanes;
      const std::int64_t wr = st.split_re[k];
      const std::int64_t wi = st.split_im[k];
      for (int r = 0; r < rows; ++r) {
        const std::size_t l0 = static_cast<std::size_t>(r) * cb;
        std::int32_t* o = out + pixel(r0 + r, k, 2 * bins, ops) + c0;
        std::int32_t* oi = o + static_cast<std::size_t>(bins) * ops;
        st.run.split_forward(cb, z.re + ka + l0, z.im + ka + l0, z.re + kb + l0, z.im + kb + l0, wr,
                             wi, o, oi);
      }
    }
  }
}

// The column transforms over H: forward in place, inverse into the packed rows of `out`.
template <bool kInverse>
void columns(const PlanState& st, const std::int32_t* in, std::size_t ips, std::int32_t* out,
             std::size_t ops, int c0, int cb, const Scratch& s) {
  detail::column_pass<kInverse, false>(
      st.h, st.w, in, ips, out, ops, c0, cb, s, [&](std::size_t lanes, Split a, Split b) {
        return (kInverse ? st.run.inverse : st.run.forward)(st.col, lanes, a, b);
      });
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
        st.run.split_inverse(cb, xk, xk + ops, xb, xb + ops, wr, wi, s.a.re + at, s.a.im + at);
      }
    }
    const Split z = st.run.inverse(st.row, lanes, s.a, s.b);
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
  detail::carve_split_scratch<Split>(carver, h, w, channels);
  return carver.used();
}

Status FixedRfft2Plan::init(int h, int w, std::span<std::byte> persistent) {
  if (frac_bits_for(h, w) < 0) {
    return invalid_argument(
        "fixed rfft2: H and W must be powers of two with W >= 2 and H*W <= "
        "2^22, got H=" +
        std::to_string(h) + " W=" + std::to_string(w));
  }
  PANONAV_RETURN_IF_ERROR(
      detail::check_persistent(persistent, persistent_bytes(h, w), h, w, kPlanName));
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
  detail::run_channel_blocks<PlanState, Split>(
      state_, scratch, c_begin, c_end, kPlanName,
      [&](const PlanState& st, const Scratch& s, int c0, int cb) {
        forward_rows(st, in, in_pixel_stride, zero_point, out, out_pixel_stride, c0, cb, s);
        if (st.h > 1) columns<false>(st, out, out_pixel_stride, out, out_pixel_stride, c0, cb, s);
      });
}

void FixedRfft2Plan::inverse(const std::int32_t* in, std::size_t in_pixel_stride, std::int32_t* out,
                             std::size_t out_pixel_stride, int c_begin, int c_end,
                             std::span<std::byte> scratch) const {
  detail::run_channel_blocks<PlanState, Split>(
      state_, scratch, c_begin, c_end, kPlanName,
      [&](const PlanState& st, const Scratch& s, int c0, int cb) {
        columns<true>(st, in, in_pixel_stride, out, out_pixel_stride, c0, cb, s);
        inverse_rows(st, out, out_pixel_stride, c0, cb, s);
      });
}

}  // namespace panonav::fft
