// SPDX-License-Identifier: Apache-2.0
#include "fft/complex_fft.hpp"

#include <cmath>
#include <cstdint>
#include <utility>

#include "fft/radix_butterflies.hpp"

namespace panonav::fft::detail {
namespace {

constexpr double kTwoPi = 6.283185307179586476925286766559;

// Radix 4 first: it needs the fewest multiplies per point and covers the powers of two that
// dominate the network's sizes; a leftover 2, then 3 and 5, then whatever primes remain.
int next_radix(int n) {
  if (n % 4 == 0) return 4;
  for (int r : {2, 3, 5}) {
    if (n % r == 0) return r;
  }
  for (int r = 7; static_cast<long long>(r) * r <= n; r += 2) {
    if (n % r == 0) return r;
  }
  return n;
}

bool has_dedicated_butterfly(int r) {
  return r == 2 || r == 3 || r == 4 || r == 5;
}

}  // namespace

void unit_root(std::int64_t k, std::int64_t n, float& re, float& im) {
  k %= n;
  if (k < 0) k += n;
  if ((4 * k) % n == 0) {
    static constexpr float kRe[4] = {1.0f, 0.0f, -1.0f, 0.0f};
    static constexpr float kIm[4] = {0.0f, -1.0f, 0.0f, 1.0f};
    const std::int64_t quarter = 4 * k / n;
    re = kRe[quarter];
    im = kIm[quarter];
    return;
  }
  // k is reduced first so that large k lose no precision in the angle.
  const double angle = -kTwoPi * static_cast<double>(k) / static_cast<double>(n);
  re = static_cast<float>(std::cos(angle));
  im = static_cast<float>(std::sin(angle));
}

bool build_complex_fft(int n, SpanCarver& carver, ComplexFftPlan& plan) {
  plan = ComplexFftPlan{};
  plan.n = n;
  if (n < 1 || n > kMaxFftLength) return false;
  int remaining = n;
  int stride = 1;
  while (remaining > 1) {
    if (plan.num_stages == kMaxFftStages) return false;
    FftStage& st = plan.stages[plan.num_stages++];
    st.radix = next_radix(remaining);
    st.m = remaining / st.radix;
    st.stride = stride;
    const std::size_t count =
        static_cast<std::size_t>(st.m) * static_cast<std::size_t>(st.radix - 1);
    float* tw_re = carver.take<float>(count);
    float* tw_im = carver.take<float>(count);
    float* root_re = nullptr;
    float* root_im = nullptr;
    if (!has_dedicated_butterfly(st.radix)) {
      root_re = carver.take<float>(static_cast<std::size_t>(st.radix));
      root_im = carver.take<float>(static_cast<std::size_t>(st.radix));
    }
    if (carver.overflowed()) return false;
    if (!carver.measuring()) {
      for (int p = 0; p < st.m; ++p) {
        for (int t = 1; t < st.radix; ++t) {
          const std::size_t at =
              static_cast<std::size_t>(p) * static_cast<std::size_t>(st.radix - 1) +
              static_cast<std::size_t>(t - 1);
          unit_root(static_cast<std::int64_t>(p) * t, remaining, tw_re[at], tw_im[at]);
        }
      }
      if (root_re != nullptr) {
        for (int j = 0; j < st.radix; ++j) unit_root(j, st.radix, root_re[j], root_im[j]);
      }
    }
    st.tw_re = tw_re;
    st.tw_im = tw_im;
    st.root_re = root_re;
    st.root_im = root_im;
    stride *= st.radix;
    remaining = st.m;
  }
  return true;
}

namespace {

void run_stage(const FftStage& st, std::size_t lanes, SplitView x, SplitView y) {
  const std::size_t sl = static_cast<std::size_t>(st.stride) * lanes;
  const std::size_t ms = static_cast<std::size_t>(st.m) * sl;
  const std::size_t r = static_cast<std::size_t>(st.radix);
  for (int p = 0; p < st.m; ++p) {
    const std::size_t pu = static_cast<std::size_t>(p);
    const float* xr = x.re + pu * sl;
    const float* xi = x.im + pu * sl;
    float* yr = y.re + r * pu * sl;
    float* yi = y.im + r * pu * sl;
    const float* twr = st.tw_re + pu * (r - 1);
    const float* twi = st.tw_im + pu * (r - 1);
    const bool tw = p != 0;
    // Output leg t starts t * sl floats after y.
    float* r0 = yr;
    float* i0 = yi;
    float* r1 = yr + sl;
    float* i1 = yi + sl;
    float* r2 = yr + 2 * sl;
    float* i2 = yi + 2 * sl;
    float* r3 = yr + 3 * sl;
    float* i3 = yi + 3 * sl;
    float* r4 = yr + 4 * sl;
    float* i4 = yi + 4 * sl;
    switch (st.radix) {
      case 2:
        tw ? radix2_group<true>(sl, ms, xr, xi, r0, i0, r1, i1, twr, twi)
           : radix2_group<false>(sl, ms, xr, xi, r0, i0, r1, i1, twr, twi);
        break;
      case 3:
        tw ? radix3_group<true>(sl, ms, xr, xi, r0, i0, r1, i1, r2, i2, twr, twi)
           : radix3_group<false>(sl, ms, xr, xi, r0, i0, r1, i1, r2, i2, twr, twi);
        break;
      case 4:
        tw ? radix4_group<true>(sl, ms, xr, xi, r0, i0, r1, i1, r2, i2, r3, i3, twr, twi)
           : radix4_group<false>(sl, ms, xr, xi, r0, i0, r1, i1, r2, i2, r3, i3, twr, twi);
        break;
      case 5:
        tw ? radix5_group<true>(sl, ms, xr, xi, r0, i0, r1, i1, r2, i2, r3, i3, r4, i4, twr, twi)
           : radix5_group<false>(sl, ms, xr, xi, r0, i0, r1, i1, r2, i2, r3, i3, r4, i4, twr, twi);
        break;
      default:
        generic_group(st.radix, sl, ms, xr, xi, yr, yi, st.root_re, st.root_im, tw ? twr : nullptr,
                      tw ? twi : nullptr);
        break;
    }
  }
}

}  // namespace

SplitView run_complex_fft(const ComplexFftPlan& plan, std::size_t lanes, SplitView a, SplitView b) {
  for (int s = 0; s < plan.num_stages; ++s) {
    run_stage(plan.stages[s], lanes, a, b);
    std::swap(a, b);
  }
  return a;
}

}  // namespace panonav::fft::detail
