// SPDX-License-Identifier: Apache-2.0
#include "vision/row_resize.hpp"

#include <string>
#include <utility>

#include "vision/resize_taps.hpp"

namespace panonav::vision {
namespace {

constexpr int kMaxSide = 1 << 16;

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

template <int kTaps>
void horizontal_fixed(const float* acc, const std::int32_t* index, const float* weight, int out_w,
                      float* out) {
  for (int x = 0; x < out_w; ++x) {
    const std::int32_t* rx = index + static_cast<std::ptrdiff_t>(x) * kTaps;
    const float* wx = weight + static_cast<std::ptrdiff_t>(x) * kTaps;
    const float* p = acc + rx[0];
    float r = wx[0] * p[0], g = wx[0] * p[1], b = wx[0] * p[2];
    for (int k = 1; k < kTaps; ++k) {
      p = acc + rx[k];
      r += wx[k] * p[0];
      g += wx[k] * p[1];
      b += wx[k] * p[2];
    }
    out[0] = r;
    out[1] = g;
    out[2] = b;
    out += kRgbChannels;
  }
}

void horizontal_any(const float* acc, const std::int32_t* index, const float* weight, int taps,
                    int out_w, float* out) {
  for (int x = 0; x < out_w; ++x) {
    const std::int32_t* rx = index + static_cast<std::ptrdiff_t>(x) * taps;
    const float* wx = weight + static_cast<std::ptrdiff_t>(x) * taps;
    const float* p = acc + rx[0];
    float r = wx[0] * p[0], g = wx[0] * p[1], b = wx[0] * p[2];
    for (int k = 1; k < taps; ++k) {
      p = acc + rx[k];
      r += wx[k] * p[0];
      g += wx[k] * p[1];
      b += wx[k] * p[2];
    }
    out[0] = r;
    out[1] = g;
    out[2] = b;
    out += kRgbChannels;
  }
}

void horizontal(const float* acc, const std::int32_t* index, const float* weight, int taps,
                int out_w, float* out) {
  switch (taps) {
    case 1:
      return horizontal_fixed<1>(acc, index, weight, out_w, out);
    case 2:
      return horizontal_fixed<2>(acc, index, weight, out_w, out);
    case 4:
      return horizontal_fixed<4>(acc, index, weight, out_w, out);
    case 5:
      return horizontal_fixed<5>(acc, index, weight, out_w, out);
    default:
      return horizontal_any(acc, index, weight, taps, out_w, out);
  }
}

}  // namespace

Result<RowResizer> RowResizer::create(const RowResizeSpec& s) {
  const int sides[] = {s.src_width, s.src_height, s.dst_width, s.dst_height};
  for (int side : sides) {
    if (side <= 0 || side > kMaxSide) {
      return invalid_argument("resize " + std::to_string(s.src_width) + "x" +
                              std::to_string(s.src_height) + " -> " + std::to_string(s.dst_width) +
                              "x" + std::to_string(s.dst_height) + ": every side must be in [1, " +
                              std::to_string(kMaxSide) + "]");
    }
  }
  const int tx = detail::resize_tap_count(s.filter_x, s.src_width, s.dst_width);
  const int ty = detail::resize_tap_count(s.filter_y, s.src_height, s.dst_height);
  if (tx <= 0 || ty <= 0) return invalid_argument("resize: unknown filter");
  const std::size_t nx = static_cast<std::size_t>(s.dst_width) * static_cast<std::size_t>(tx);
  const std::size_t ny = static_cast<std::size_t>(s.dst_height) * static_cast<std::size_t>(ty);
  const std::size_t row_floats = static_cast<std::size_t>(s.src_width) * kRgbChannels;

  RowResizer r;
  r.row_bytes_ = align_up(row_floats);
  std::size_t at = 0;
  auto take = [&at](std::size_t bytes) {
    const std::size_t offset = at;
    at += align_up(bytes);
    return offset;
  };
  const std::size_t x_index = take(nx * sizeof(std::int32_t));
  const std::size_t x_weight = take(nx * sizeof(float));
  const std::size_t y_index = take(ny * sizeof(std::int32_t));
  const std::size_t y_weight = take(ny * sizeof(float));
  const std::size_t acc = take(row_floats * sizeof(float));
  const std::size_t rows = take(r.row_bytes_ * static_cast<std::size_t>(ty));
  const std::size_t cached = take(sizeof(const std::uint8_t*) * static_cast<std::size_t>(ty));
  const std::size_t cached_y = take(sizeof(std::int32_t) * static_cast<std::size_t>(ty));
  const std::size_t tap_rows = take(sizeof(const std::uint8_t*) * static_cast<std::size_t>(ty));
  r.memory_ = AlignedBuffer(at);
  if (r.memory_.failed()) {
    return resource_exhausted("resize: out of memory for " + std::to_string(at) + " bytes");
  }
  std::byte* base = r.memory_.data();
  auto* xi = reinterpret_cast<std::int32_t*>(base + x_index);
  auto* xw = reinterpret_cast<float*>(base + x_weight);
  auto* yi = reinterpret_cast<std::int32_t*>(base + y_index);
  auto* yw = reinterpret_cast<float*>(base + y_weight);
  detail::fill_resize_taps(s.filter_x, s.src_width, s.dst_width, tx, xi, xw);
  detail::fill_resize_taps(s.filter_y, s.src_height, s.dst_height, ty, yi, yw);
  // The horizontal pass reads interleaved RGB, so its indices become float offsets; the
  // uint8 -> [0, 1] scale rides on the vertical weights, saving a multiply per sample.
  for (std::size_t i = 0; i < nx; ++i) xi[i] *= kRgbChannels;
  for (std::size_t i = 0; i < ny; ++i) yw[i] /= 255.0f;
  r.spec_ = s;
  r.x_ = {tx, xi, xw};
  r.y_ = {ty, yi, yw};
  r.acc_ = reinterpret_cast<float*>(base + acc);
  r.rows_ = reinterpret_cast<std::uint8_t*>(base + rows);
  r.cached_ = reinterpret_cast<const std::uint8_t**>(base + cached);
  r.cached_y_ = reinterpret_cast<std::int32_t*>(base + cached_y);
  r.tap_rows_ = reinterpret_cast<const std::uint8_t**>(base + tap_rows);
  return r;
}

void RowResizer::run(FetchRgbRow fetch, void* context, MutableFloatImageView dst) {
  const RowResizeSpec& s = spec_;
  const int taps = y_.taps;
  for (int k = 0; k < taps; ++k) cached_y_[k] = -1;
  const std::size_t n = static_cast<std::size_t>(s.src_width) * kRgbChannels;
  const std::uint8_t** rows = tap_rows_;
  for (int y = 0; y < s.dst_height; ++y) {
    const std::int32_t* ry = y_.index + static_cast<std::ptrdiff_t>(y) * taps;
    const float* wy = y_.weight + static_cast<std::ptrdiff_t>(y) * taps;
    for (int k = 0; k < taps; ++k) {
      // The rows of one output span at most `taps` consecutive source rows, so slot
      // row % taps never evicts a row this output still needs.
      const int row = ry[k];
      const int slot = row % taps;
      if (cached_y_[slot] != row) {
        cached_[slot] = fetch(context, row, rows_ + static_cast<std::size_t>(slot) * row_bytes_);
        cached_y_[slot] = row;
      }
      rows[k] = cached_[slot];
    }
    vertical(rows, wy, taps, n, acc_);
    horizontal(acc_, x_.index, x_.weight, x_.taps, s.dst_width, dst.row(y));
  }
}

}  // namespace panonav::vision
