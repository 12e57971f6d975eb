// SPDX-License-Identifier: Apache-2.0
// The two passes of RowResizer, written once and compiled once per instruction set
// (row_resize_passes__baseline.cpp, row_resize_passes__avx2.cpp): the compiler vectorises the
// vertical pass for each. The component is built without multiply-add contraction
// (src/vision/CMakeLists.txt), so every variant rounds each multiply and each add the same way
// and gives the same bits. Included inside an anonymous namespace, so
// each file's copies stay its own.

// Vertical pass with the tap count known at compile time: every output float is written once,
// with the sum taken in tap order (the same order as the generic loop, so the same bits).
template <int kTaps>
void vertical_fixed(const std::uint8_t* const* rows, const float* w, std::size_t n, float* acc) {
  for (std::size_t i = 0; i < n; ++i) {
    float s = w[0] * static_cast<float>(rows[0][i]);
    for (int k = 1; k < kTaps; ++k) s += w[k] * static_cast<float>(rows[k][i]);
    acc[i] = s;
  }
}

void vertical_any(const std::uint8_t* const* rows, const float* w, int taps, std::size_t n,
                  float* acc) {
  for (std::size_t i = 0; i < n; ++i) acc[i] = w[0] * static_cast<float>(rows[0][i]);
  for (int k = 1; k < taps; ++k) {
    for (std::size_t i = 0; i < n; ++i) acc[i] += w[k] * static_cast<float>(rows[k][i]);
  }
}

void vertical(const std::uint8_t* const* rows, const float* w, int taps, std::size_t n,
              float* acc) {
  switch (taps) {
    case 1:
      return vertical_fixed<1>(rows, w, n, acc);
    case 2:
      return vertical_fixed<2>(rows, w, n, acc);
    case 3:
      return vertical_fixed<3>(rows, w, n, acc);
    case 4:
      return vertical_fixed<4>(rows, w, n, acc);
    case 5:
      return vertical_fixed<5>(rows, w, n, acc);
    case 6:
      return vertical_fixed<6>(rows, w, n, acc);
    default:
      return vertical_any(rows, w, taps, n, acc);
  }
}

// step: floats from a sample's R to its G (1 interleaved, the row width planar).
template <int kTaps>
void horizontal_fixed(const float* acc, std::size_t step, const std::int32_t* index,
                      const float* weight, int out_w, float* out) {
  const float* acc_g = acc + step;
  const float* acc_b = acc + 2 * step;
  for (int x = 0; x < out_w; ++x) {
    const std::int32_t* rx = index + static_cast<std::ptrdiff_t>(x) * kTaps;
    const float* wx = weight + static_cast<std::ptrdiff_t>(x) * kTaps;
    float r = wx[0] * acc[rx[0]], g = wx[0] * acc_g[rx[0]], b = wx[0] * acc_b[rx[0]];
    for (int k = 1; k < kTaps; ++k) {
      r += wx[k] * acc[rx[k]];
      g += wx[k] * acc_g[rx[k]];
      b += wx[k] * acc_b[rx[k]];
    }
    out[0] = r;
    out[1] = g;
    out[2] = b;
    out += kRgbChannels;
  }
}

void horizontal_any(const float* acc, std::size_t step, const std::int32_t* index,
                    const float* weight, int taps, int out_w, float* out) {
  const float* acc_g = acc + step;
  const float* acc_b = acc + 2 * step;
  for (int x = 0; x < out_w; ++x) {
    const std::int32_t* rx = index + static_cast<std::ptrdiff_t>(x) * taps;
    const float* wx = weight + static_cast<std::ptrdiff_t>(x) * taps;
    float r = wx[0] * acc[rx[0]], g = wx[0] * acc_g[rx[0]], b = wx[0] * acc_b[rx[0]];
    for (int k = 1; k < taps; ++k) {
      r += wx[k] * acc[rx[k]];
      g += wx[k] * acc_g[rx[k]];
      b += wx[k] * acc_b[rx[k]];
    }
    out[0] = r;
    out[1] = g;
    out[2] = b;
    out += kRgbChannels;
  }
}

void horizontal(const float* acc, std::size_t step, const std::int32_t* index,
                const float* weight, int taps, int out_w, float* out) {
  switch (taps) {
    case 1:
      return horizontal_fixed<1>(acc, step, index, weight, out_w, out);
    case 2:
      return horizontal_fixed<2>(acc, step, index, weight, out_w, out);
    case 4:
      return horizontal_fixed<4>(acc, step, index, weight, out_w, out);
    case 5:
      return horizontal_fixed<5>(acc, step, index, weight, out_w, out);
    default:
      return horizontal_any(acc, step, index, weight, taps, out_w, out);
  }
}

