// SPDX-License-Identifier: Apache-2.0
// uint8 RGB -> float RGB in [0, 1] at another size: the network's input conversion. Each filter
// is defined by the PyTorch operation it reproduces on the image taken as float / 255:
//   kBilinear: interpolate(mode='bilinear', align_corners=False)
//   kBicubic:  interpolate(mode='bicubic', align_corners=False), a = -0.75, borders clamped, no
//              antialias. Cubic overshoot is kept: results may lie slightly outside [0, 1].
//   kArea:     the exact box filter (each output pixel averages the source area it covers, with
//              fractional weights at its edges). Equals adaptive_avg_pool2d (interpolate
//              mode='area') and OpenCV's INTER_AREA whenever one size divides the other.
// The plan holds every index and weight, computed once for one pair of sizes; run() then
// allocates nothing.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "base/aligned_buffer.hpp"
#include "panonav/status.hpp"
#include "vision/image.hpp"

namespace panonav::vision {

enum class ResizeFilter : std::uint8_t { kBilinear, kBicubic, kArea };

const char* resize_filter_name(ResizeFilter filter);

struct ResizeSpec {
  int src_width = 0;
  int src_height = 0;
  int dst_width = 0;
  int dst_height = 0;
  ResizeFilter filter = ResizeFilter::kBicubic;
};

class ResizePlan {
 public:
  // Bytes of tables and scratch that create(spec, memory) needs.
  static Result<std::size_t> needed_bytes(const ResizeSpec& spec);

  // Tables and scratch are placed in `memory` (at least needed_bytes(spec) bytes, aligned to at
  // least alignof(float)). The caller keeps `memory` alive, and lends it to nothing else, for as
  // long as the plan is used.
  static Result<ResizePlan> create(const ResizeSpec& spec, std::span<std::byte> memory);

  // Same, with memory that the plan allocates here, once, and owns.
  static Result<ResizePlan> create(const ResizeSpec& spec);

  const ResizeSpec& spec() const { return spec_; }

  // Resizes `src` into `dst`; their sizes must be the spec's. Allocates nothing on success.
  // Writes the plan's scratch row, so one call at a time per plan.
  Status run(ImageView src, MutableFloatImageView dst);

 private:
  struct Axis {
    int taps = 0;                         // per output sample; unused taps have weight 0
    const std::int32_t* index = nullptr;  // [out][taps] source sample
    const float* weight = nullptr;        // [out][taps]
  };

  ResizeSpec spec_;
  Axis x_;
  Axis y_;
  float* scratch_ = nullptr;  // one vertically filtered source row, src_width * 3 floats
  AlignedBuffer owned_;
};

}  // namespace panonav::vision
