// SPDX-License-Identifier: Apache-2.0
// Batched complex FFT of one length n, mixed radix (4, 2, 3, 5, any other prime by a direct
// DFT of that factor), in the self-sorting Stockham form so no digit-reversal pass is needed.
// Data are "split": separate real and imaginary arrays, each holding n elements of `lanes`
// contiguous floats. Every butterfly then runs the same arithmetic over a contiguous run of
// floats, which is what lets the compiler vectorise across channels.
#pragma once

#include <cstddef>
#include <cstdint>

#include "fft/span_carver.hpp"

namespace panonav::fft::detail {

// log2 of the largest supported length is the most stages a factorisation can need.
inline constexpr int kMaxFftStages = 32;
inline constexpr int kMaxFftLength = 1 << 20;

struct FftStage {
  int radix = 1;
  int m = 1;       // butterflies per group: (remaining length) / radix
  int stride = 1;  // product of the radices of the earlier stages
  // m * (radix - 1) twiddles exp(-2 pi i p t / (radix m)), indexed [p][t - 1].
  const float* tw_re = nullptr;
  const float* tw_im = nullptr;
  // radix roots exp(-2 pi i j / radix); only for the direct-DFT (generic) radices.
  const float* root_re = nullptr;
  const float* root_im = nullptr;
};

struct ComplexFftPlan {
  int n = 0;
  int num_stages = 0;
  FftStage stages[kMaxFftStages];
};

struct SplitView {
  float* re;
  float* im;
};

// exp(-2 pi i k / n) rounded to float, computed in double; exact at multiples of n / 4 so that,
// for example, the Nyquist bin of a real transform gets an imaginary part of exactly zero.
void unit_root(std::int64_t k, std::int64_t n, float& re, float& im);

// Factorises n (1 <= n <= kMaxFftLength) and places the twiddle tables with `carver`. In
// measuring mode only the space is counted. Returns false if the carver ran out of room.
bool build_complex_fft(int n, SpanCarver& carver, ComplexFftPlan& plan);

// Forward (e^{-i...}) unscaled transform of n elements of `lanes` floats. `a` holds the input;
// `a` and `b` are both overwritten and the returned view (one of them) holds the output.
// The inverse transform is this one applied with re and im swapped on input and output.
SplitView run_complex_fft(const ComplexFftPlan& plan, std::size_t lanes, SplitView a, SplitView b);

}  // namespace panonav::fft::detail
