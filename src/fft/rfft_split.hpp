// SPDX-License-Identifier: Apache-2.0
// The step between a real length-W signal and the W/2-point complex FFT of z[n] = x[2n] +
// i x[2n+1]. With w = exp(-2 pi i k / W) and N = W / 2:
//   forward  X[k] = (Z[k] + conj Z[N-k]) / 2 - i w (Z[k] - conj Z[N-k]) / 2,  k = 0..N
//   inverse  Z[k] = (X[k] + conj X[N-k]) + i conj(w) (X[k] - conj X[N-k]),    k = 0..N-1
// (the inverse leaves the 1/2 and the 1/N of the half-length inverse to the caller's scale).
// Each function handles `n` lanes (channels) of one bin.
#pragma once

namespace panonav::fft::detail {

// a = Z[k], b = Z[(N - k) mod N]; writes Re X[k] and Im X[k].
inline void split_forward(int n, const float* __restrict ar, const float* __restrict ai,
                          const float* __restrict br, const float* __restrict bi, float wr,
                          float wi, float* __restrict out_re, float* __restrict out_im) {
  for (int c = 0; c < n; ++c) {
    const float er = 0.5f * (ar[c] + br[c]);
    const float ei = 0.5f * (ai[c] - bi[c]);
    const float orr = 0.5f * (ai[c] + bi[c]);
    const float oi = -0.5f * (ar[c] - br[c]);
    out_re[c] = er + wr * orr - wi * oi;
    out_im[c] = ei + wr * oi + wi * orr;
  }
}

// xr, xi = X[k] and br, bi = X[N - k] for 0 < k < N; writes scale * Z[k].
inline void split_inverse(int n, const float* __restrict xr, const float* __restrict xi,
                          const float* __restrict br, const float* __restrict bi, float wr,
                          float wi, float scale, float* __restrict zr, float* __restrict zi) {
  for (int c = 0; c < n; ++c) {
    const float sr = xr[c] + br[c];
    const float si = xi[c] - bi[c];
    const float dr = xr[c] - br[c];
    const float di = xi[c] + bi[c];
    const float tr = dr * wr + di * wi;
    const float ti = di * wr - dr * wi;
    zr[c] = scale * (sr - ti);
    zi[c] = scale * (si + tr);
  }
}

// k = 0, where X[0] and X[N] count as real (irfft ignores their imaginary parts).
inline void split_inverse_dc(int n, const float* __restrict x0, const float* __restrict xn,
                             float scale, float* __restrict zr, float* __restrict zi) {
  for (int c = 0; c < n; ++c) {
    zr[c] = scale * (x0[c] + xn[c]);
    zi[c] = scale * (x0[c] - xn[c]);
  }
}

}  // namespace panonav::fft::detail
