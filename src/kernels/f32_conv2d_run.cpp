// SPDX-License-Identifier: Apache-2.0
// The per-frame side of the packed convolution. A task owns a range of pixel tiles and a range
// of cout blocks; for each reduction chunk it sweeps its tiles, builds each tile's indirection
// table (one input pointer per pixel and tap, zero padding pointing at a zero row, circular
// padding wrapping) and runs the micro-kernel once per block. No allocation, no failure.
#include <cassert>
#include <cstddef>
#include <cstdint>

#include "kernels/conv2d_task_range.hpp"
#include "kernels/f32_conv2d.hpp"
#include "kernels/f32_conv2d_layout.hpp"
#include "kernels/f32_conv2d_packed.hpp"
#include "kernels/f32_conv2d_ukernel.hpp"

namespace panonav::kernels {
namespace {

// Fills the tile's indirection table for the m pixels from p0 and the chunk from c0, and
// tap[t] with the indices of the taps kept: those touching the input for at least one pixel
// (taps wholly in zero padding would only add zero products). Returns the number kept; sets
// *step to the pixel step of a uniform table (one pointer per tap) or to 0 for a general one
// (m pointers per tap). Both give the same pointers, hence the same bits. With merge_rows a
// uniform table holds one entry per kernel row (its kw taps read as one run of kw * kc).
std::size_t build_tile_table(const Conv2dShape& s, const float* in, std::size_t in_stride,
                             const float* zeros, std::size_t p0, std::size_t m, std::size_t c0,
                             bool merge_rows, const float** a, std::uint32_t* tap,
                             std::size_t* step, bool* merged) {
  const int oy = static_cast<int>(p0 / static_cast<std::size_t>(s.out_w));
  const int ox = static_cast<int>(p0 % static_cast<std::size_t>(s.out_w));
  const std::size_t row_floats = static_cast<std::size_t>(s.in_w) * in_stride;
  std::size_t n = 0;

  const int ix_first = ox * s.stride - s.pad;
  const int ix_last = (ox + static_cast<int>(m) - 1) * s.stride - s.pad + s.kw - 1;
  if (ox + static_cast<int>(m) <= s.out_w && ix_first >= 0 && ix_last < s.in_w) {
    for (int ky = 0; ky < s.kh; ++ky) {
      const int iy = conv2d_source_index(oy * s.stride - s.pad + ky, s.in_h, s.padding);
      if (iy < 0) continue;
      const float* row = in + static_cast<std::size_t>(iy) * row_floats + c0;
      for (int kx = 0; kx < (merge_rows ? 1 : s.kw); ++kx) {
        a[n] = row + static_cast<std::size_t>(ix_first + kx) * in_stride;
        tap[n++] = static_cast<std::uint32_t>(ky * s.kw + kx);
      }
    }
    *step = static_cast<std::size_t>(s.stride) * in_stride;
    *merged = merge_rows;
    return n;
  }

  int iy0[kF32Conv2dMaxMr];
  int ix0[kF32Conv2dMaxMr];
  for (std::size_t i = 0, y = oy, x = ox; i < m; ++i) {
    iy0[i] = static_cast<int>(y) * s.stride - s.pad;
    ix0[i] = static_cast<int>(x) * s.stride - s.pad;
    if (++x == static_cast<std::size_t>(s.out_w)) {
      x = 0;
      ++y;
    }
  }
  const float* zero = zeros + c0;
  for (int ky = 0; ky < s.kh; ++ky) {
    const float* row[kF32Conv2dMaxMr];
    for (std::size_t i = 0; i < m; ++i) {
      const int iy = conv2d_source_index(iy0[i] + ky, s.in_h, s.padding);
      row[i] = iy < 0 ? nullptr : in + static_cast<std::size_t>(iy) * row_floats + c0;
    }
    for (int kx = 0; kx < s.kw; ++kx) {
      const float** dst = a + n * m;
      bool any = false;
      for (std::size_t i = 0; i < m; ++i) {
        const int ix = conv2d_source_index(ix0[i] + kx, s.in_w, s.padding);
        if (row[i] != nullptr && ix >= 0) {
          dst[i] = row[i] + static_cast<std::size_t>(ix) * in_stride;
          any = true;
        } else {
          dst[i] = zero;
        }
      }
      if (any) tap[n++] = static_cast<std::uint32_t>(ky * s.kw + kx);
    }
  }
  *step = 0;
  *merged = false;
  return n;
}

}  // namespace

void f32_conv2d_run(const PackedConv2d& packed, const Conv2dArgs& args, const F32Conv2dTasks& tasks,
                    int task, void* scratch) {
  assert(scratch != nullptr);
  const auto [b_begin, b_end, t_begin, t_end] = conv2d_task_of(packed, tasks, task);
  const Conv2dShape& s = packed.shape;
  const F32Conv2dUkernel& k = *packed.ukernel;

  const std::size_t taps = static_cast<std::size_t>(s.kh) * s.kw;
  const auto** a = static_cast<const float**>(scratch);
  auto* tap = reinterpret_cast<std::uint32_t*>(a + taps * k.mr);
  const std::size_t pixels = static_cast<std::size_t>(s.out_h) * s.out_w;
  const bool dot = k.kind == F32Conv2dUkernelKind::kDot;
  const std::size_t cin_padded =
      dot ? (static_cast<std::size_t>(s.cin) + k.vw - 1) / k.vw * k.vw : s.cin;
  const std::size_t block_floats = taps * cin_padded * k.nr;

  F32Conv2dMicroArgs p;
  p.a = a;
  p.tap = tap;
  p.c_stride = args.out_pixel_stride;
  p.activation = packed.activation;
  p.residual_mode = packed.residual_mode;
  p.r_stride = args.residual_pixel_stride;
  p.r_scale = args.residual_scale;

  // Rows of kw taps are contiguous in a dense input and, with one chunk, in the weights too
  // (kDot pads each tap's channels to vw, so there only when vw divides cin).
  const bool merge_rows = s.kw > 1 && packed.chunks == 1 &&
                          args.in_pixel_stride == static_cast<std::size_t>(s.cin) &&
                          (!dot || s.cin % k.vw == 0);

  for (int chunk = 0; chunk < packed.chunks; ++chunk) {
    const std::size_t c0 = static_cast<std::size_t>(chunk) * packed.kc;
    const std::size_t kcc = s.cin - c0 < static_cast<std::size_t>(packed.kc)
                                ? s.cin - c0
                                : static_cast<std::size_t>(packed.kc);
    const bool first = chunk == 0;
    p.kc = kcc;
    p.load_c = !first || args.accumulate;
    p.last = chunk + 1 == packed.chunks;
    for (int g0 = b_begin; g0 < b_end; g0 += packed.group_blocks) {
      const int g1 = g0 + packed.group_blocks < b_end ? g0 + packed.group_blocks : b_end;
      for (int t = t_begin; t < t_end; ++t) {
        const std::size_t p0 = static_cast<std::size_t>(t) * k.mr;
        const std::size_t m = pixels - p0 < static_cast<std::size_t>(k.mr)
                                  ? pixels - p0
                                  : static_cast<std::size_t>(k.mr);
        p.m = m;
        bool merged = false;
        p.n_taps = build_tile_table(s, args.in, args.in_pixel_stride, packed.zeros, p0, m, c0,
                                    merge_rows, a, tap, &p.a_step, &merged);
        p.k_len = merged ? kcc * s.kw : kcc;
        for (int b = g0; b < g1; ++b) {
          const std::size_t co = static_cast<std::size_t>(b) * k.nr;
          const std::size_t width = f32_conv2d_block_width(s, k, b);
          p.nc = f32_conv2d_block_channels(s, k.nr, b);
          p.w = packed.weights + block_floats * b + (dot ? 0 : taps * c0 * width);
          p.c = args.out + p0 * args.out_pixel_stride + co;
          p.bias = first && packed.bias != nullptr ? packed.bias + co : nullptr;
          p.slopes = packed.slopes != nullptr ? packed.slopes + co : nullptr;
          p.r = args.residual != nullptr ? args.residual + p0 * args.residual_pixel_stride + co
                                         : nullptr;
          k.fn(p);
        }
      }
    }
  }
}

}  // namespace panonav::kernels
