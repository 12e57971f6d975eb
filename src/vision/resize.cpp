// SPDX-License-Identifier: Apache-2.0
#include "vision/resize.hpp"

#include <cstdint>
#include <string>
#include <utility>

#include "vision/resize_taps.hpp"

namespace panonav::vision {
namespace {

// Keeps any one table from sharing a cache line with the next.
constexpr std::size_t kSectionAlign = 64;

// The largest side accepted; beyond it index arithmetic in int32 tables could overflow.
constexpr int kMaxSide = 1 << 20;

struct Layout {
  int taps_x = 0;
  int taps_y = 0;
  std::size_t x_index = 0, x_weight = 0, y_index = 0, y_weight = 0, scratch = 0;  // offsets
  std::size_t total = 0;
};

std::string describe(const ResizeSpec& s) {
  return std::string(resize_filter_name(s.filter)) + " resize " + std::to_string(s.src_width) +
         "x" + std::to_string(s.src_height) + " -> " + std::to_string(s.dst_width) + "x" +
         std::to_string(s.dst_height);
}

Status validate(const ResizeSpec& s) {
  const int sides[] = {s.src_width, s.src_height, s.dst_width, s.dst_height};
  for (int side : sides) {
    if (side <= 0 || side > kMaxSide) {
      return invalid_argument(describe(s) + ": every side must be in [1, " +
                              std::to_string(kMaxSide) + "]");
    }
  }
  if (s.filter != ResizeFilter::kBilinear && s.filter != ResizeFilter::kBicubic &&
      s.filter != ResizeFilter::kArea) {
    return invalid_argument("resize: unknown filter " + std::to_string(static_cast<int>(s.filter)));
  }
  return Status::ok();
}

Layout plan_layout(const ResizeSpec& s) {
  Layout l;
  l.taps_x = detail::resize_tap_count(s.filter, s.src_width, s.dst_width);
  l.taps_y = detail::resize_tap_count(s.filter, s.src_height, s.dst_height);
  const std::size_t nx = static_cast<std::size_t>(s.dst_width) * static_cast<std::size_t>(l.taps_x);
  const std::size_t ny =
      static_cast<std::size_t>(s.dst_height) * static_cast<std::size_t>(l.taps_y);
  std::size_t at = 0;
  auto take = [&at](std::size_t bytes) {
    const std::size_t offset = at;
    at += align_up(bytes, kSectionAlign);
    return offset;
  };
  l.x_index = take(nx * sizeof(std::int32_t));
  l.x_weight = take(nx * sizeof(float));
  l.y_index = take(ny * sizeof(std::int32_t));
  l.y_weight = take(ny * sizeof(float));
  l.scratch = take(static_cast<std::size_t>(s.src_width) * kRgbChannels * sizeof(float));
  l.total = at;
  return l;
}

Status check_view(const char* what, int width, int height, std::size_t row_stride,
                  std::size_t min_stride, bool null_data, const ResizeSpec& s, int want_w,
                  int want_h) {
  if (width != want_w || height != want_h) {
    return invalid_argument(describe(s) + ": " + what + " is " + std::to_string(width) + "x" +
                            std::to_string(height));
  }
  if (null_data) return invalid_argument(describe(s) + ": " + what + " has no data");
  if (row_stride < min_stride) {
    return invalid_argument(describe(s) + ": " + what + " row stride " +
                            std::to_string(row_stride) + " is below " + std::to_string(min_stride));
  }
  return Status::ok();
}

}  // namespace

const char* resize_filter_name(ResizeFilter filter) {
  switch (filter) {
    case ResizeFilter::kBilinear:
      return "bilinear";
    case ResizeFilter::kBicubic:
      return "bicubic";
    case ResizeFilter::kArea:
      return "area";
  }
  return "unknown";
}

Result<std::size_t> ResizePlan::needed_bytes(const ResizeSpec& spec) {
  PANONAV_RETURN_IF_ERROR(validate(spec));
  return plan_layout(spec).total;
}

Result<ResizePlan> ResizePlan::create(const ResizeSpec& spec, std::span<std::byte> memory) {
  PANONAV_RETURN_IF_ERROR(validate(spec));
  const Layout l = plan_layout(spec);
  if (memory.size() < l.total) {
    return resource_exhausted(describe(spec) + ": plan needs " + std::to_string(l.total) +
                              " bytes, given " + std::to_string(memory.size()));
  }
  if (reinterpret_cast<std::uintptr_t>(memory.data()) % alignof(float) != 0) {
    return invalid_argument(describe(spec) + ": plan memory is not aligned for float");
  }
  std::byte* base = memory.data();
  auto* x_index = reinterpret_cast<std::int32_t*>(base + l.x_index);
  auto* x_weight = reinterpret_cast<float*>(base + l.x_weight);
  auto* y_index = reinterpret_cast<std::int32_t*>(base + l.y_index);
  auto* y_weight = reinterpret_cast<float*>(base + l.y_weight);
  detail::fill_resize_taps(spec.filter, spec.src_width, spec.dst_width, l.taps_x, x_index,
                           x_weight);
  detail::fill_resize_taps(spec.filter, spec.src_height, spec.dst_height, l.taps_y, y_index,
                           y_weight);
  // The horizontal pass reads interleaved RGB floats, so store its indices as float offsets.
  const std::size_t nx = static_cast<std::size_t>(spec.dst_width) * l.taps_x;
  for (std::size_t i = 0; i < nx; ++i) x_index[i] *= kRgbChannels;
  // Folding the uint8 -> [0, 1] scale into the vertical weights saves a multiply per sample.
  const std::size_t ny = static_cast<std::size_t>(spec.dst_height) * l.taps_y;
  for (std::size_t i = 0; i < ny; ++i) y_weight[i] /= 255.0f;

  ResizePlan plan;
  plan.spec_ = spec;
  plan.x_ = {l.taps_x, x_index, x_weight};
  plan.y_ = {l.taps_y, y_index, y_weight};
  plan.scratch_ = reinterpret_cast<float*>(base + l.scratch);
  return plan;
}

Result<ResizePlan> ResizePlan::create(const ResizeSpec& spec) {
  PANONAV_ASSIGN_OR_RETURN(const std::size_t bytes, needed_bytes(spec));
  AlignedBuffer owned(bytes);
  if (owned.failed()) {
    return resource_exhausted(describe(spec) + ": out of memory for " + std::to_string(bytes) +
                              " bytes of tables");
  }
  PANONAV_ASSIGN_OR_RETURN(ResizePlan plan, create(spec, owned.span()));
  // The tables point into the buffer's heap block, which moving the buffer does not relocate.
  plan.owned_ = std::move(owned);
  return plan;
}

Status ResizePlan::run(ImageView src, MutableFloatImageView dst) {
  const ResizeSpec& s = spec_;
  const std::size_t src_row = static_cast<std::size_t>(s.src_width) * kRgbChannels;
  const std::size_t dst_row = static_cast<std::size_t>(s.dst_width) * kRgbChannels;
  PANONAV_RETURN_IF_ERROR(check_view("source", src.width, src.height, src.row_stride, src_row,
                                     src.data == nullptr, s, s.src_width, s.src_height));
  PANONAV_RETURN_IF_ERROR(check_view("destination", dst.width, dst.height, dst.row_stride, dst_row,
                                     dst.data == nullptr, s, s.dst_width, s.dst_height));
  // Vertical pass first: it reads uint8 rows once per tap and leaves one float row, so the only
  // scratch is a single source-width row instead of a whole intermediate image.
  float* const acc = scratch_;
  for (int y = 0; y < s.dst_height; ++y) {
    const std::int32_t* ry = y_.index + static_cast<std::ptrdiff_t>(y) * y_.taps;
    const float* wy = y_.weight + static_cast<std::ptrdiff_t>(y) * y_.taps;
    {
      const std::uint8_t* in = src.row(ry[0]);
      const float w = wy[0];
      for (std::size_t i = 0; i < src_row; ++i) acc[i] = w * static_cast<float>(in[i]);
    }
    for (int k = 1; k < y_.taps; ++k) {
      const float w = wy[k];
      if (w == 0.0f) continue;  // padding taps of the area filter
      const std::uint8_t* in = src.row(ry[k]);
      for (std::size_t i = 0; i < src_row; ++i) acc[i] += w * static_cast<float>(in[i]);
    }
    float* out = dst.row(y);
    for (int x = 0; x < s.dst_width; ++x) {
      const std::int32_t* rx = x_.index + static_cast<std::ptrdiff_t>(x) * x_.taps;
      const float* wx = x_.weight + static_cast<std::ptrdiff_t>(x) * x_.taps;
      float r = 0.0f, g = 0.0f, b = 0.0f;
      for (int k = 0; k < x_.taps; ++k) {
        const float* p = acc + rx[k];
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
  return Status::ok();
}

}  // namespace panonav::vision
