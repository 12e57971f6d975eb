// SPDX-License-Identifier: Apache-2.0
// The expectations the FFT tests compare against: double-precision DFTs evaluated straight
// from their definitions (a sum per output, no fast algorithm), one channel at a time.
#pragma once

#include <cmath>
#include <complex>
#include <cstddef>
#include <numbers>
#include <vector>

namespace panonav::fft::testing {

using cd = std::complex<double>;

// roots[j] = exp(sign * 2 pi i j / n); the sums index it with (k * n') mod n.
inline std::vector<cd> unit_roots(int n, int sign) {
  std::vector<cd> r(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j) {
    const double a = sign * 2.0 * std::numbers::pi * j / n;
    r[static_cast<std::size_t>(j)] = cd(std::cos(a), std::sin(a));
  }
  return r;
}

// x: H x W real (row major). Returns H x (W/2+1) bins of the unnormalised 2-D DFT.
inline std::vector<cd> reference_rfft2(const std::vector<double>& x, int h, int w) {
  const int wf = w / 2 + 1;
  const std::vector<cd> rw = unit_roots(w, -1);
  const std::vector<cd> rh = unit_roots(h, -1);
  std::vector<cd> rows(static_cast<std::size_t>(h) * wf);
  for (int y = 0; y < h; ++y) {
    for (int k = 0; k < wf; ++k) {
      cd acc = 0;
      for (int n = 0; n < w; ++n) {
        acc += x[static_cast<std::size_t>(y) * w + n] * rw[static_cast<std::size_t>(k * n % w)];
      }
      rows[static_cast<std::size_t>(y) * wf + k] = acc;
    }
  }
  std::vector<cd> out(rows.size());
  for (int k1 = 0; k1 < h; ++k1) {
    for (int k = 0; k < wf; ++k) {
      cd acc = 0;
      for (int y = 0; y < h; ++y) {
        acc +=
            rows[static_cast<std::size_t>(y) * wf + k] * rh[static_cast<std::size_t>(k1 * y % h)];
      }
      out[static_cast<std::size_t>(k1) * wf + k] = acc;
    }
  }
  return out;
}

// torch.fft.irfft2 from its definition: inverse DFT over H of every column, then
// x[n] = (1/W) [Re Y0 + (-1)^n Re Y[W/2] + 2 sum_{k=1}^{W/2-1} Re(Y[k] e^{2 pi i k n / W})].
// y: H x (W/2+1) bins, any values (need not be Hermitian). Returns H x W.
inline std::vector<double> reference_irfft2(const std::vector<cd>& y, int h, int w) {
  const int wf = w / 2 + 1;
  const int half = w / 2;
  const std::vector<cd> rw = unit_roots(w, +1);
  const std::vector<cd> rh = unit_roots(h, +1);
  std::vector<cd> cols(y.size());
  for (int n1 = 0; n1 < h; ++n1) {
    for (int k = 0; k < wf; ++k) {
      cd acc = 0;
      for (int k1 = 0; k1 < h; ++k1) {
        acc += y[static_cast<std::size_t>(k1) * wf + k] * rh[static_cast<std::size_t>(k1 * n1 % h)];
      }
      cols[static_cast<std::size_t>(n1) * wf + k] = acc / static_cast<double>(h);
    }
  }
  std::vector<double> x(static_cast<std::size_t>(h) * w);
  for (int n1 = 0; n1 < h; ++n1) {
    const cd* row = &cols[static_cast<std::size_t>(n1) * wf];
    for (int n = 0; n < w; ++n) {
      double acc = row[0].real() + (n % 2 == 0 ? 1.0 : -1.0) * row[half].real();
      for (int k = 1; k < half; ++k) {
        acc += 2.0 * (row[k] * rw[static_cast<std::size_t>(k * n % w)]).real();
      }
      x[static_cast<std::size_t>(n1) * w + n] = acc / w;
    }
  }
  return x;
}

}  // namespace panonav::fft::testing
