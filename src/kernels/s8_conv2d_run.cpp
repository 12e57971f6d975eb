// SPDX-License-Identifier: Apache-2.0
// The per-frame side of the packed int8 convolution. A task owns a range of pixel tiles and a
// range of cout blocks; per tile it builds the indirection table (one input pointer per pixel
// and tap; zero padding points at the zero-point row, circular padding wraps) and runs the
// micro-kernel once per block. Every tap is kept, even one wholly in padding: the bias
// correction counts all taps. No allocation, no failure.
#include <cassert>
#include <cstddef>
#include <cstdint>

#include "kernels/conv2d_task_range.hpp"
#include "kernels/s8_conv2d_packed.hpp"
#include "kernels/s8_conv2d_ukernel.hpp"

namespace panonav::kernels {
namespace {

// Tap offsets from a pixel's top-left input pixel, for windows wholly inside the input: the
// table entries of such a pixel are then one add each, with no padding test (most pixels of
// a frame; the thin layers spend more time here than in the micro-kernel).
constexpr std::size_t kMaxFastTaps = 64;
struct TapOffsets {
  bool usable = false;
  std::size_t off[kMaxFastTaps];
};

void tap_offsets(const Conv2dShape& s, std::size_t in_stride, TapOffsets* t) {
  const std::size_t taps = static_cast<std::size_t>(s.kh) * s.kw;
  t->usable = taps <= kMaxFastTaps;
  if (!t->usable) return;
  for (int ky = 0; ky < s.kh; ++ky) {
    for (int kx = 0; kx < s.kw; ++kx) {
      t->off[static_cast<std::size_t>(ky) * s.kw + kx] =
          (static_cast<std::size_t>(ky) * s.in_w + static_cast<std::size_t>(kx)) * in_stride;
    }
  }
}

void build_tile_table(const Conv2dShape& s, const std::int8_t* in, std::size_t in_stride,
                      const std::int8_t* pad, const TapOffsets& to, std::size_t p0, std::size_t m,
                      const std::int8_t** a) {
  int oy = static_cast<int>(p0 / static_cast<std::size_t>(s.out_w));
  int ox = static_cast<int>(p0 % static_cast<std::size_t>(s.out_w));
  const std::size_t taps = static_cast<std::size_t>(s.kh) * s.kw;
  for (std::size_t i = 0; i < m; ++i) {
    const int iy0 = oy * s.stride - s.pad;
    const int ix0 = ox * s.stride - s.pad;
    if (to.usable && iy0 >= 0 && iy0 + s.kh <= s.in_h && ix0 >= 0 && ix0 + s.kw <= s.in_w) {
      const std::int8_t* base =
          in + (static_cast<std::size_t>(iy0) * s.in_w + static_cast<std::size_t>(ix0)) * in_stride;
      for (std::size_t t = 0; t < taps; ++t) a[t * m + i] = base + to.off[t];
    } else {
      for (int ky = 0; ky < s.kh; ++ky) {
        const int iy = conv2d_source_index(iy0 + ky, s.in_h, s.padding);
        for (int kx = 0; kx < s.kw; ++kx) {
          const int ix = conv2d_source_index(ix0 + kx, s.in_w, s.padding);
          const std::size_t t = static_cast<std::size_t>(ky) * s.kw + kx;
          a[t * m + i] =
              iy < 0 || ix < 0
                  ? pad
                  : in + (static_cast<std::size_t>(iy) * s.in_w + static_cast<std::size_t>(ix)) *
                             in_stride;
        }
      }
    }
    if (++ox == s.out_w) {
      ox = 0;
      ++oy;
    }
  }
}

}  // namespace

void s8_conv2d_run(const PackedS8Conv2d& packed, const S8Conv2dArgs& args,
                   const S8Conv2dTasks& tasks, int task, void* scratch) {
  assert(scratch != nullptr);
  const auto [b_begin, b_end, t_begin, t_end] = conv2d_task_of(packed, tasks, task);
  const Conv2dShape& s = packed.shape;
  const S8Conv2dUkernel& k = *packed.ukernel;

  const std::size_t taps = static_cast<std::size_t>(s.kh) * s.kw;
  const std::size_t pixels = static_cast<std::size_t>(s.out_h) * s.out_w;
  const auto** a = static_cast<const std::int8_t**>(scratch);

  S8Conv2dMicroArgs p;
  p.a = a;
  p.n_taps = taps;
  p.kc = static_cast<std::size_t>(s.cin);
  p.w_group_stride = static_cast<std::size_t>(k.nr) * k.group;
  p.w_tap_stride = static_cast<std::size_t>(packed.kgroups) * p.w_group_stride;
  p.c_stride = args.out_pixel_stride;
  p.zero_point = packed.out_zero_point;
  p.qmin = packed.qmin;
  p.qmax = packed.qmax;
  const std::size_t block_bytes = taps * p.w_tap_stride;
  TapOffsets to;
  tap_offsets(s, args.in_pixel_stride, &to);

  for (int t = t_begin; t < t_end; ++t) {
    const std::size_t p0 = static_cast<std::size_t>(t) * k.mr;
    const std::size_t m =
        pixels - p0 < static_cast<std::size_t>(k.mr) ? pixels - p0 : static_cast<std::size_t>(k.mr);
    build_tile_table(s, args.in, args.in_pixel_stride, packed.pad, to, p0, m, a);
    p.m = m;
    for (int b = b_begin; b < b_end; ++b) {
      const std::size_t co = static_cast<std::size_t>(b) * k.nr;
      const std::size_t left = static_cast<std::size_t>(s.cout) - co;
      p.nc = left < static_cast<std::size_t>(k.nr) ? left : static_cast<std::size_t>(k.nr);
      p.w = packed.weights + block_bytes * b;
      p.c = args.out + p0 * args.out_pixel_stride + co;
      p.bias = packed.bias + co;
      p.multiplier = packed.multiplier + co;
      p.rshift = packed.rshift + co;
      p.neg_multiplier = packed.neg_multiplier + co;
      p.neg_rshift = packed.neg_rshift + co;
      k.fn(p);
    }
  }
}

}  // namespace panonav::kernels
