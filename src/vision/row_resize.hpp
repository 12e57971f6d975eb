// SPDX-License-Identifier: Apache-2.0
// A separable resize that pulls its uint8 RGB source one row at a time, so a frame can be
// converted (YUYV, NV12, a fisheye remap) row by row as the filter needs it, instead of into a
// whole intermediate image: each source row is produced once, used while it is hot in cache,
// and only `taps` rows are kept. The output is float RGB in [0, 1] (the engine input).
//
// Pixel centres: output pixel o along an axis covers [o, o + 1) * in / out in source units and
// samples at (o + 0.5) * in / out - 0.5 (align_corners = False). The filters are those of
// ResizePlan (resize_taps.cpp): kArea the exact box average of that interval, kBilinear and
// kBicubic (Keys, a = -0.75) interpolation at the sample point, borders clamped.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>

#include "base/aligned_buffer.hpp"
#include "panonav/status.hpp"
#include "vision/image.hpp"
#include "vision/resize.hpp"
#include "vision/row_resize_passes.hpp"

namespace panonav::vision {

struct RowResizeSpec {
  int src_width = 0;
  int src_height = 0;
  int dst_width = 0;
  int dst_height = 0;
  ResizeFilter filter_x = ResizeFilter::kArea;
  ResizeFilter filter_y = ResizeFilter::kArea;
  // Source rows are three planes (src_width bytes of R, then G, then B) instead of interleaved
  // RGB; the output is interleaved either way.
  bool planar = false;
  // The instruction set of the passes (row_resize_passes()); unset: the process's,
  // kernels::selected_isa_or_scalar(). Every choice gives the same bits.
  std::optional<kernels::Isa> isa;
};

// Makes source row `y` available: either returns a pointer to an existing row (an RGB24 frame)
// or writes src_width * 3 bytes (in the spec's layout) into `scratch` and returns it. Called with y
// in non-decreasing order within one run(), at most once per row.
using FetchRgbRow = const std::uint8_t* (*)(void* context, int y, std::uint8_t* scratch);

class RowResizer {
 public:
  RowResizer() = default;
  // Allocates every table and row buffer, once.
  static Result<RowResizer> create(const RowResizeSpec& spec);

  const RowResizeSpec& spec() const { return spec_; }
  int taps_y() const { return y_.taps; }
  // The instruction set of the passes in use ("avx2", "baseline").
  const char* isa() const { return passes_.isa; }
  // Bytes of tables and row buffers allocated by create().
  std::size_t allocated_bytes() const { return memory_.size(); }

  // Resizes the source that `fetch` produces into `dst`, whose size must be the spec's (the
  // caller checks; this is the per-frame path). Allocates nothing.
  void run(FetchRgbRow fetch, void* context, MutableFloatImageView dst);

 private:
  struct Axis {
    int taps = 0;
    const std::int32_t* index = nullptr;  // [out][taps]; x: offsets of the R sample
    const float* weight = nullptr;        // [out][taps]; y: divided by 255
  };

  RowResizeSpec spec_;
  detail::RowResizePasses passes_{};
  Axis x_;
  Axis y_;
  std::size_t channel_step_ = 1;           // floats from a pixel's R to its G (1 or src_width)
  float* acc_ = nullptr;                   // one vertically filtered row, src_width * 3 floats
  std::uint8_t* rows_ = nullptr;           // taps_y cached source rows
  std::size_t row_bytes_ = 0;              // stride between cached rows
  const std::uint8_t** cached_ = nullptr;  // [taps_y] where each slot's row is
  std::int32_t* cached_y_ = nullptr;       // [taps_y] which row each slot holds, -1 for none
  const std::uint8_t** tap_rows_ =
      nullptr;  // [taps_y] the rows of the current output, in tap order
  AlignedBuffer memory_;
};

}  // namespace panonav::vision
