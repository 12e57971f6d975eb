// SPDX-License-Identifier: Apache-2.0
// Start-up side of the packed convolution: the micro-kernel registry, the choice of kernel,
// the memory layout, the task grid and validation. Packing is in f32_conv2d_pack.cpp and the
// per-frame run in f32_conv2d_run.cpp.
#include "kernels/f32_conv2d.hpp"
#include "kernels/conv2d_task_range.hpp"
#include "kernels/f32_conv2d_packed.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <string>

#include "kernels/f32_conv2d_layout.hpp"
#include "kernels/f32_conv2d_ukernel.hpp"

namespace panonav::kernels {
namespace {

constexpr F32Conv2dUkernel kUkernels[] = {
#define PANONAV_F32_CONV2D_UKERNEL(isa, kind, mr, nr, vw, fn) \
  {#fn, isa, F32Conv2dUkernelKind::kind, mr, nr, vw, &fn},
#include "kernels/f32_conv2d_ukernels.inc"
#undef PANONAV_F32_CONV2D_UKERNEL
};

constexpr bool ukernels_fit() {
  for (const F32Conv2dUkernel& k : kUkernels) {
    if (k.mr < 1 || k.mr > kF32Conv2dMaxMr || k.vw < 1) return false;
    if (k.kind == F32Conv2dUkernelKind::kChannels && k.nr % k.vw != 0) return false;
  }
  return true;
}
static_assert(ukernels_fit(), "micro-kernels need 1 <= mr <= kF32Conv2dMaxMr (and vw | nr)");

// A block's weights for one reduction chunk should stay in L2 while every tile of a task
// streams through them; a group of blocks sharing each input tile fits in L2 together.
constexpr std::size_t kChunkPanelBytes = 128 * 1024;
constexpr std::size_t kGroupBytes = 512 * 1024;
// Weight panels up to this size stay in L1 while a task sweeps its tiles.
constexpr double kL1PanelBytes = 32 * 1024;
// Tasks below this many multiply-accumulates cost more in hand-off than they balance.
constexpr double kMinTaskMacs = 1 << 19;
constexpr int kTasksPerThread = 8;

constexpr int kMaxDim = 1 << 16;
constexpr int kMaxKernel = 64;
constexpr long long kMaxPixels = 1LL << 28;

std::size_t align64(std::size_t n) {
  return (n + 63) / 64 * 64;
}

// Relative cycles per reduction step of an m x n register tile (n vectors, or n dot
// products): the largest of FMA throughput (2 per cycle), load throughput and FMA latency
// (4 cycles per dependent accumulator), plus loop overhead. The m input loads hit L1 (a tile's
// input is small and reused); the n weight vectors cost 1/2 cycle each from L1, but about 2
// from L2, which is where they come from when the block's weight panel outgrows L1.
// Beyond about 10 input pointers x86-64 runs out of general registers and reloads the rest
// from the stack every step. Measured on AVX-512: with n >= 2 (FMA-bound steps) 12-pixel
// tiles trail 6- and 8-pixel ones by 5-10%; with n == 1 they still win, so only the former
// pays.
double tile_step_cost(int m, int n, bool weights_in_l1) {
  const double fma = m * n / 2.0;
  const double loads = weights_in_l1 ? (m + n) / 2.0 : m / 2.0 + 2.0 * n;
  const double spills = m > 10 && n >= 2 ? 0.5 * (m - 10) : 0.0;
  return std::max({fma, loads, 4.0}) + 1.0 + spills;
}

// Relative cycles of one tile of m pixels in block b: its reduction steps, the indirection
// table and, for kDot, the lane reductions and scalar epilogue.
double tile_cost(const Conv2dShape& s, const F32Conv2dUkernel& k, int m, int b, int kc) {
  const double taps = static_cast<double>(s.kh) * s.kw;
  const double table = 2.0 * m * taps;
  const int width = f32_conv2d_block_width(s, k, b);
  if (k.kind == F32Conv2dUkernelKind::kDot) {
    const int vectors = (s.cin + k.vw - 1) / k.vw;
    const bool in_l1 = taps * vectors * k.vw * width * sizeof(float) <= kL1PanelBytes;
    return taps * vectors * tile_step_cost(m, width, in_l1) + 8.0 * m * width + table;
  }
  const bool in_l1 = taps * kc * width * sizeof(float) <= kL1PanelBytes;
  return taps * s.cin * tile_step_cost(m, width / k.vw, in_l1) + table;
}

double ukernel_cost(const Conv2dShape& s, const F32Conv2dUkernel& k) {
  const long long pixels = static_cast<long long>(s.out_h) * s.out_w;
  const long long full = pixels / k.mr;
  const int rem = static_cast<int>(pixels % k.mr);
  const int blocks = (s.cout + k.nr - 1) / k.nr;
  const int kc = f32_conv2d_layout(s, k).kc;
  double cost = 0.0;
  for (int b = 0; b < blocks; ++b) {
    cost += static_cast<double>(full) * tile_cost(s, k, k.mr, b, kc);
    if (rem > 0) cost += tile_cost(s, k, rem, b, kc);
  }
  return cost;
}

bool ranges_overlap(std::uintptr_t a0, std::uintptr_t a1, std::uintptr_t b0, std::uintptr_t b1) {
  return a0 < b1 && b0 < a1;
}

// Whether two strided views (count pixels of `ca` floats every `sa` floats, likewise b) share
// an element. Channel slices of one tensor with the same pixel stride interleave without
// sharing, which the modular test recognises; anything else is judged by address range.
bool views_overlap(const float* a, std::size_t sa, std::size_t ca, const float* b, std::size_t sb,
                   std::size_t cb, std::size_t pixels_a, std::size_t pixels_b) {
  const auto a0 = reinterpret_cast<std::uintptr_t>(a);
  const auto b0 = reinterpret_cast<std::uintptr_t>(b);
  const std::uintptr_t a1 = a0 + ((pixels_a - 1) * sa + ca) * sizeof(float);
  const std::uintptr_t b1 = b0 + ((pixels_b - 1) * sb + cb) * sizeof(float);
  if (!ranges_overlap(a0, a1, b0, b1)) return false;
  const std::uintptr_t diff = b0 > a0 ? b0 - a0 : a0 - b0;
  if (sa != sb || diff % sizeof(float) != 0) return true;
  // b starts d floats after a (d may be negative): b's channel k of pixel q equals a's channel
  // j of pixel p when j - k == d (mod stride).
  const std::size_t s = sa;
  const std::size_t d_mod = (diff / sizeof(float)) % s;
  const std::size_t r = b0 >= a0 ? d_mod : (s - d_mod) % s;
  return r < ca || s - r < cb;
}

}  // namespace

std::span<const F32Conv2dUkernel> f32_conv2d_ukernels() {
  return kUkernels;
}

Status f32_conv2d_check_shape(const Conv2dShape& s) {
  const auto in_range = [](int v, int hi) { return v >= 1 && v <= hi; };
  if (!in_range(s.in_h, kMaxDim) || !in_range(s.in_w, kMaxDim) || !in_range(s.out_h, kMaxDim) ||
      !in_range(s.out_w, kMaxDim) || !in_range(s.cin, kMaxDim) || !in_range(s.cout, kMaxDim)) {
    return invalid_argument("conv2d: sizes must be in [1, 65536], got in " +
                            std::to_string(s.in_h) + "x" + std::to_string(s.in_w) + "x" +
                            std::to_string(s.cin) + ", out " + std::to_string(s.out_h) + "x" +
                            std::to_string(s.out_w) + "x" + std::to_string(s.cout));
  }
  if (!in_range(s.kh, kMaxKernel) || !in_range(s.kw, kMaxKernel) ||
      !in_range(s.stride, kMaxKernel) || s.pad < 0 || s.pad > kMaxKernel) {
    return invalid_argument("conv2d: kernel " + std::to_string(s.kh) + "x" + std::to_string(s.kw) +
                            ", stride " + std::to_string(s.stride) + ", pad " +
                            std::to_string(s.pad) +
                            " out of range (kernel and stride 1..64, pad 0..64)");
  }
  if (static_cast<long long>(s.in_h) * s.in_w > kMaxPixels ||
      static_cast<long long>(s.out_h) * s.out_w > kMaxPixels) {
    return invalid_argument("conv2d: more than 2^28 pixels");
  }
  const int want_h = (s.in_h + 2 * s.pad - s.kh) / s.stride + 1;
  const int want_w = (s.in_w + 2 * s.pad - s.kw) / s.stride + 1;
  if (s.in_h + 2 * s.pad < s.kh || s.in_w + 2 * s.pad < s.kw || s.out_h != want_h ||
      s.out_w != want_w) {
    return invalid_argument("conv2d: output " + std::to_string(s.out_h) + "x" +
                            std::to_string(s.out_w) + " does not follow from input " +
                            std::to_string(s.in_h) + "x" + std::to_string(s.in_w) + ", kernel " +
                            std::to_string(s.kh) + "x" + std::to_string(s.kw) + ", stride " +
                            std::to_string(s.stride) + ", pad " + std::to_string(s.pad));
  }
  return Status::ok();
}

const F32Conv2dUkernel* f32_conv2d_choose(const Conv2dShape& shape, Isa isa) {
  const F32Conv2dUkernel* best = nullptr;
  double best_cost = 0.0;
  for (const F32Conv2dUkernel& k : kUkernels) {
    if (k.isa != isa) continue;
    // kDot only where channel vectors cannot be filled: its many re-reads of the input per
    // block lose to kChannels otherwise, more than the cost model captures.
    if (k.kind == F32Conv2dUkernelKind::kDot && shape.cout >= k.vw) continue;
    const double cost = ukernel_cost(shape, k);
    if (best == nullptr || cost < best_cost) {
      best = &k;
      best_cost = cost;
    }
  }
  return best;
}

F32Conv2dLayout f32_conv2d_layout(const Conv2dShape& s, const F32Conv2dUkernel& k) {
  F32Conv2dLayout l;
  l.taps = s.kh * s.kw;
  const bool dot = k.kind == F32Conv2dUkernelKind::kDot;
  // kDot keeps whole dot products in registers, so its reduction is never split.
  const int cin_padded = dot ? (s.cin + k.vw - 1) / k.vw * k.vw : s.cin;
  const std::size_t step_bytes = static_cast<std::size_t>(l.taps) * k.nr * sizeof(float);
  const int kc_max = static_cast<int>(std::max<std::size_t>(1, kChunkPanelBytes / step_bytes));
  if (dot || s.cin <= kc_max) {
    l.kc = s.cin;
  } else {
    // Equal chunks, rounded to 4 channels so chunk starts stay 16-byte aligned in the input.
    const int chunks = (s.cin + kc_max - 1) / kc_max;
    l.kc = std::min(s.cin, ((s.cin + chunks - 1) / chunks + 3) / 4 * 4);
  }
  l.chunks = (s.cin + l.kc - 1) / l.kc;
  l.blocks = (s.cout + k.nr - 1) / k.nr;
  const long long pixels = static_cast<long long>(s.out_h) * s.out_w;
  l.tiles = static_cast<int>((pixels + k.mr - 1) / k.mr);
  const std::size_t panel = step_bytes * static_cast<std::size_t>(dot ? cin_padded : l.kc);
  l.group_blocks = static_cast<int>(std::clamp<std::size_t>(kGroupBytes / panel, 1, l.blocks));
  l.block_floats = static_cast<std::size_t>(l.taps) * cin_padded * k.nr;
  const std::size_t last_width = f32_conv2d_block_width(s, k, l.blocks - 1);
  const std::size_t weight_floats =
      l.block_floats * (l.blocks - 1) + static_cast<std::size_t>(l.taps) * cin_padded * last_width;
  const std::size_t channel_floats = static_cast<std::size_t>(l.blocks) * k.nr;
  l.weights_offset = 0;
  l.bias_offset = align64(weight_floats * sizeof(float));
  l.slopes_offset = l.bias_offset + align64(channel_floats * sizeof(float));
  l.zeros_offset = l.slopes_offset + align64(channel_floats * sizeof(float));
  l.total_bytes = l.zeros_offset + align64(static_cast<std::size_t>(s.cin) * sizeof(float));
  return l;
}

std::size_t f32_conv2d_packed_bytes(const Conv2dShape& shape, const F32Conv2dUkernel& ukernel) {
  if (!f32_conv2d_check_shape(shape).is_ok()) return 0;
  return f32_conv2d_layout(shape, ukernel).total_bytes;
}

F32Conv2dTasks f32_conv2d_tasks(const PackedConv2d& packed, int threads) {
  F32Conv2dTasks t;
  if (threads <= 1 || packed.ukernel == nullptr) return t;
  const long long target = conv2d_task_target(packed.shape, packed.tiles, packed.blocks, threads,
                                              kTasksPerThread, kMinTaskMacs);
  // Split output channels first: a block group's weights then stream from memory once.
  t.block_groups = static_cast<int>(std::min<long long>(packed.blocks, target));
  t.tile_groups = static_cast<int>(
      std::min<long long>(packed.tiles, (target + t.block_groups - 1) / t.block_groups));
  return t;
}

std::size_t f32_conv2d_scratch_bytes(const PackedConv2d& packed) {
  if (packed.ukernel == nullptr) return 0;
  const std::size_t taps = static_cast<std::size_t>(packed.shape.kh) * packed.shape.kw;
  return align64(taps * packed.ukernel->mr * sizeof(const float*) + taps * sizeof(std::uint32_t));
}

Status f32_conv2d_check_args(const PackedConv2d& packed, const Conv2dArgs& args) {
  const Conv2dShape& s = packed.shape;
  if (packed.ukernel == nullptr) return failed_precondition("conv2d: not packed");
  if (args.in == nullptr || args.out == nullptr) {
    return invalid_argument("conv2d: input and output tensors are required");
  }
  if (args.in_pixel_stride < static_cast<std::size_t>(s.cin) ||
      args.out_pixel_stride < static_cast<std::size_t>(s.cout)) {
    return invalid_argument("conv2d: pixel strides " + std::to_string(args.in_pixel_stride) +
                            " (in) and " + std::to_string(args.out_pixel_stride) +
                            " (out) must be at least cin " + std::to_string(s.cin) + " and cout " +
                            std::to_string(s.cout));
  }
  const std::size_t in_pixels = static_cast<std::size_t>(s.in_h) * s.in_w;
  const std::size_t out_pixels = static_cast<std::size_t>(s.out_h) * s.out_w;
  if (views_overlap(args.out, args.out_pixel_stride, s.cout, args.in, args.in_pixel_stride, s.cin,
                    out_pixels, in_pixels)) {
    return invalid_argument("conv2d: output overlaps the input");
  }
  if (packed.residual_mode != ResidualMode::kNone) {
    if (args.residual == nullptr || args.residual_pixel_stride < static_cast<std::size_t>(s.cout)) {
      return invalid_argument("conv2d: residual_mode needs a residual with pixel stride >= cout " +
                              std::to_string(s.cout));
    }
    if (views_overlap(args.out, args.out_pixel_stride, s.cout, args.residual,
                      args.residual_pixel_stride, s.cout, out_pixels, out_pixels)) {
      return invalid_argument("conv2d: output overlaps the residual");
    }
  }
  return Status::ok();
}

}  // namespace panonav::kernels
