// SPDX-License-Identifier: Apache-2.0
#include "vision/row_resize.hpp"

#include <string>
#include <utility>

#include "vision/resize_taps.hpp"
#include "vision/row_resize_passes.hpp"

namespace panonav::vision {
namespace {

constexpr int kMaxSide = 1 << 16;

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
  if (s.isa && !kernels::isa_usable(*s.isa)) {
    return unsupported(std::string("resize: this CPU or build cannot run ISA ") +
                       kernels::isa_name(*s.isa));
  }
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
  // Interleaved rows put pixel i's R at float 3 i; planar rows at i. The uint8 -> [0, 1] scale
  // rides on the vertical weights, saving a multiply per sample.
  if (!s.planar) {
    for (std::size_t i = 0; i < nx; ++i) xi[i] *= kRgbChannels;
  }
  r.channel_step_ = s.planar ? static_cast<std::size_t>(s.src_width) : 1;
  for (std::size_t i = 0; i < ny; ++i) yw[i] /= 255.0f;
  r.spec_ = s;
  r.passes_ = s.isa ? detail::row_resize_passes(*s.isa) : detail::best_row_resize_passes();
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
    passes_.vertical(rows, wy, taps, n, acc_);
    passes_.horizontal(acc_, channel_step_, x_.index, x_.weight, x_.taps, s.dst_width, dst.row(y));
  }
}

}  // namespace panonav::vision
