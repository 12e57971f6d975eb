// SPDX-License-Identifier: Apache-2.0
// Start-up side of the packed int8 convolution: the micro-kernel registry, the choice of
// kernel, the memory layout, packing (zero point folded into the bias), the task grid and
// validation. The per-frame run is in s8_conv2d_run.cpp.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>

#include "kernels/conv2d_task_range.hpp"
#include "kernels/f32_conv2d_packed.hpp"  // f32_conv2d_check_shape: the same shape rules
#include "kernels/s8_conv2d_packed.hpp"
#include "kernels/s8_conv2d_ukernel.hpp"

namespace panonav::kernels {
namespace {

constexpr S8Conv2dUkernel kUkernels[] = {
#define PANONAV_S8_CONV2D_UKERNEL(isa, ext, mr, nr, lanes, group, offset, fn) \
  {#fn, isa, ext, mr, nr, lanes, group, offset, &fn},
#include "kernels/s8_conv2d_ukernels.inc"
#undef PANONAV_S8_CONV2D_UKERNEL
};

constexpr int kMaxMr = 16;  // sizes nothing here, but bounds the micro-kernels' tiles
constexpr bool ukernels_fit() {
  for (const S8Conv2dUkernel& k : kUkernels) {
    if (k.mr < 1 || k.mr > kMaxMr || k.lanes < 1 || k.nr % k.lanes != 0 || k.group < 1) {
      return false;
    }
  }
  return true;
}
static_assert(ukernels_fit(), "int8 micro-kernels need 1 <= mr <= 16 and lanes | nr");

// Tasks below this many multiply-accumulates cost more in hand-off than they balance.
constexpr double kMinTaskMacs = 1 << 20;
constexpr int kTasksPerThread = 8;

std::size_t align64(std::size_t n) {
  return (n + 63) / 64 * 64;
}

struct Layout {
  int blocks = 0, tiles = 0, kgroups = 0;
  std::size_t tap_stride = 0, block_bytes = 0;
  std::size_t bias_offset = 0, mult_offset = 0, shift_offset = 0, neg_mult_offset = 0,
              neg_shift_offset = 0, pad_offset = 0, total = 0;
};

Layout layout(const Conv2dShape& s, const S8Conv2dUkernel& k) {
  Layout l;
  const std::size_t taps = static_cast<std::size_t>(s.kh) * s.kw;
  l.blocks = (s.cout + k.nr - 1) / k.nr;
  const long long pixels = static_cast<long long>(s.out_h) * s.out_w;
  l.tiles = static_cast<int>((pixels + k.mr - 1) / k.mr);
  l.kgroups = (s.cin + k.group - 1) / k.group;
  l.tap_stride = static_cast<std::size_t>(l.kgroups) * k.nr * k.group;
  l.block_bytes = taps * l.tap_stride;
  const std::size_t channels = static_cast<std::size_t>(l.blocks) * k.nr;
  const std::size_t ints = align64(channels * sizeof(std::int32_t));
  l.bias_offset = align64(l.block_bytes * l.blocks);
  l.mult_offset = l.bias_offset + ints;
  l.shift_offset = l.mult_offset + ints;
  l.neg_mult_offset = l.shift_offset + ints;
  l.neg_shift_offset = l.neg_mult_offset + ints;
  l.pad_offset = l.neg_shift_offset + ints;
  l.total = l.pad_offset + align64(static_cast<std::size_t>(s.cin));
  return l;
}

// Relative cost: the multiply-accumulates a kernel performs, padding included (pixels up to
// whole tiles, the last block's channels up to whole vectors, input channels up to whole
// groups). Ties go to the kernel listed first, the one measured fastest.
double ukernel_cost(const Conv2dShape& s, const S8Conv2dUkernel& k) {
  const double pixels = static_cast<double>(s.out_h) * s.out_w;
  const double tiles = std::ceil(pixels / k.mr);
  const int full = s.cout / k.nr;
  const int rem = s.cout % k.nr;
  const double width = full * k.nr + (rem + k.lanes - 1) / k.lanes * k.lanes;
  const double reduction =
      static_cast<double>(s.kh) * s.kw * ((s.cin + k.group - 1) / k.group) * k.group;
  return tiles * k.mr * width * reduction;
}

bool in_int8(std::int32_t v) {
  return v >= -128 && v <= 127;
}

bool ranges_overlap(std::uintptr_t a0, std::uintptr_t a1, std::uintptr_t b0, std::uintptr_t b1) {
  return a0 < b1 && b0 < a1;
}

// Whether two strided byte views share an element; channel slices of one tensor with the
// same pixel stride interleave without sharing (as in f32_conv2d.cpp).
bool views_overlap(const std::int8_t* a, std::size_t sa, std::size_t ca, const std::int8_t* b,
                   std::size_t sb, std::size_t cb, std::size_t pixels_a, std::size_t pixels_b) {
  const auto a0 = reinterpret_cast<std::uintptr_t>(a);
  const auto b0 = reinterpret_cast<std::uintptr_t>(b);
  const std::uintptr_t a1 = a0 + (pixels_a - 1) * sa + ca;
  const std::uintptr_t b1 = b0 + (pixels_b - 1) * sb + cb;
  if (!ranges_overlap(a0, a1, b0, b1)) return false;
  if (sa != sb) return true;
  const std::size_t diff = b0 > a0 ? b0 - a0 : a0 - b0;
  const std::size_t d_mod = diff % sa;
  const std::size_t r = b0 >= a0 ? d_mod : (sa - d_mod) % sa;
  return r < ca || sa - r < cb;
}

Status check_requant(const S8Conv2dParams& p) {
  const S8Requant& rq = p.requant;
  const int cout = p.shape.cout;
  if (rq.multiplier == nullptr || rq.rshift == nullptr) {
    return invalid_argument("int8 conv2d pack: requantisation multipliers and shifts required");
  }
  if (p.activation == Activation::kPrelu &&
      (rq.neg_multiplier == nullptr || rq.neg_rshift == nullptr)) {
    return invalid_argument("int8 conv2d pack: PReLU needs neg_multiplier and neg_rshift");
  }
  if (!in_int8(p.in_zero_point) || !in_int8(rq.zero_point) || !in_int8(rq.qmin) ||
      !in_int8(rq.qmax) || rq.qmin > rq.qmax) {
    return invalid_argument("int8 conv2d pack: zero points and clamp bounds must be int8 (in " +
                            std::to_string(p.in_zero_point) + ", out " +
                            std::to_string(rq.zero_point) + ", clamp [" + std::to_string(rq.qmin) +
                            ", " + std::to_string(rq.qmax) + "])");
  }
  auto bad = [](std::int32_t m, std::int32_t n, bool signed_ok) {
    const std::int64_t a = m < 0 ? -std::int64_t{m} : m;
    if (m < 0 && !signed_ok) return true;
    if (a != 0 && (a < kS8MinMultiplier || a > INT32_MAX)) return true;
    return n < kS8MinConvShift || n > kS8MaxShift;
  };
  for (int c = 0; c < cout; ++c) {
    const bool prelu = p.activation == Activation::kPrelu;
    if (bad(rq.multiplier[c], rq.rshift[c], false) ||
        (prelu && bad(rq.neg_multiplier[c], rq.neg_rshift[c], true))) {
      return invalid_argument("int8 conv2d pack: channel " + std::to_string(c) +
                              ": multiplier must be 0 or in [2^30, 2^31) (negative only for "
                              "PReLU's) and the shift in [31, 62]");
    }
  }
  return Status::ok();
}

}  // namespace

std::span<const S8Conv2dUkernel> s8_conv2d_ukernels() {
  return kUkernels;
}

bool s8_conv2d_ukernel_usable(const S8Conv2dUkernel& k) {
  return isa_usable(k.isa) && isa_extension_usable(k.extension);
}

const S8Conv2dUkernel* s8_conv2d_choose(const Conv2dShape& shape, Isa isa) {
  // Narrow outputs (at most 16 channels, one vector): costs within 1 % count as equal and the
  // tile with more pixels wins, since it amortises the per-tile work (indirection table,
  // weight loads) better than the few padded pixels that decide the cost otherwise (measured
  // on the demo's 4- and 16-channel full-resolution layers: 14x16 over 8x32, 5-8 % of the
  // int8 convolution time). Wider layers keep the strict comparison.
  const bool narrow = shape.cout <= 16;
  auto best_of = [&](Isa want, bool with_extension) -> const S8Conv2dUkernel* {
    const S8Conv2dUkernel* best = nullptr;
    double best_cost = 0;
    for (const S8Conv2dUkernel& k : kUkernels) {
      if (k.isa != want || (k.extension != IsaExtension::kNone) != with_extension ||
          !s8_conv2d_ukernel_usable(k)) {
        continue;
      }
      const double cost = ukernel_cost(shape, k);
      const bool near = narrow && cost <= best_cost * 1.01 && cost >= best_cost * 0.99;
      if (best == nullptr || (near ? k.mr > best->mr : cost < best_cost)) {
        best = &k;
        best_cost = cost;
      }
    }
    return best;
  };
  if (const S8Conv2dUkernel* k = best_of(isa, true)) return k;
  if (const S8Conv2dUkernel* k = best_of(isa, false)) return k;
  if (isa == Isa::kAvx512) {
    if (const S8Conv2dUkernel* k = best_of(Isa::kAvx2, false)) return k;
  }
  return best_of(Isa::kScalar, false);
}

std::size_t s8_conv2d_packed_bytes(const Conv2dShape& shape, const S8Conv2dUkernel& ukernel) {
  if (!f32_conv2d_check_shape(shape).is_ok()) return 0;
  return layout(shape, ukernel).total;
}

Status s8_conv2d_pack(const S8Conv2dParams& params, const S8Conv2dUkernel& ukernel,
                      std::span<std::byte> dst, PackedS8Conv2d* out) {
  const Conv2dShape& s = params.shape;
  PANONAV_RETURN_IF_ERROR(f32_conv2d_check_shape(s));
  if (out == nullptr) return invalid_argument("int8 conv2d pack: no output descriptor");
  if (params.weights == nullptr) return invalid_argument("int8 conv2d pack: weights required");
  PANONAV_RETURN_IF_ERROR(check_requant(params));
  PANONAV_RETURN_IF_ERROR(s8_conv2d_check_range(params));
  if (!s8_conv2d_ukernel_usable(ukernel)) {
    return unsupported(std::string("int8 conv2d pack: ") + ukernel.name + " needs " +
                       isa_name(ukernel.isa) + "/" + isa_extension_name(ukernel.extension) +
                       ", which this CPU or build cannot run");
  }
  const Layout l = layout(s, ukernel);
  if (dst.size() < l.total) {
    return resource_exhausted("int8 conv2d pack: buffer of " + std::to_string(dst.size()) +
                              " bytes, need " + std::to_string(l.total));
  }
  if (reinterpret_cast<std::uintptr_t>(dst.data()) % 64 != 0) {
    return invalid_argument("int8 conv2d pack: buffer must be 64-byte aligned");
  }

  std::byte* base = dst.data();
  auto* w = reinterpret_cast<std::int8_t*>(base);
  auto* bias = reinterpret_cast<std::int32_t*>(base + l.bias_offset);
  auto* mult = reinterpret_cast<std::int32_t*>(base + l.mult_offset);
  auto* shift = reinterpret_cast<std::int32_t*>(base + l.shift_offset);
  auto* neg_mult = reinterpret_cast<std::int32_t*>(base + l.neg_mult_offset);
  auto* neg_shift = reinterpret_cast<std::int32_t*>(base + l.neg_shift_offset);
  auto* pad = reinterpret_cast<std::int8_t*>(base + l.pad_offset);
  std::memset(w, 0, l.block_bytes * l.blocks);

  const std::size_t taps = static_cast<std::size_t>(s.kh) * s.kw;
  const int nr = ukernel.nr, g = ukernel.group;
  for (int co = 0; co < s.cout; ++co) {
    const int b = co / nr, j = co % nr;
    std::int8_t* wb = w + l.block_bytes * b;
    for (std::size_t t = 0; t < taps; ++t) {
      const std::int8_t* src = params.weights + (static_cast<std::size_t>(co) * taps + t) * s.cin;
      for (int ci = 0; ci < s.cin; ++ci) {
        wb[t * l.tap_stride + static_cast<std::size_t>(ci / g) * nr * g +
           static_cast<std::size_t>(j) * g + ci % g] = src[ci];
      }
    }
  }
  const std::size_t channels = static_cast<std::size_t>(l.blocks) * nr;
  const S8Requant& rq = params.requant;
  const bool prelu = params.activation == Activation::kPrelu;
  for (std::size_t co = 0; co < channels; ++co) {
    if (co >= static_cast<std::size_t>(s.cout)) {
      // Padded lanes: any valid requantisation; their results are never stored.
      bias[co] = 0;
      mult[co] = neg_mult[co] = 0;
      shift[co] = neg_shift[co] = kS8MinConvShift;
      continue;
    }
    std::int64_t sum_w = 0;
    const std::int8_t* src = params.weights + co * taps * s.cin;
    for (std::size_t i = 0; i < taps * s.cin; ++i) sum_w += src[i];
    // The kernels sum w * (x + offset) over every tap (zero padding reads the zero point), so
    // subtracting (z + offset) * sum(w) leaves the reference's sum of w * (x - z). Kept modulo
    // 2^32: the kernels' int32 sums wrap the same way and the final value fits.
    const std::int64_t b0 = params.bias != nullptr ? params.bias[co] : 0;
    const std::int64_t corrected =
        b0 - (static_cast<std::int64_t>(params.in_zero_point) + ukernel.input_offset) * sum_w;
    bias[co] = static_cast<std::int32_t>(static_cast<std::uint32_t>(corrected));
    mult[co] = rq.multiplier[co];
    shift[co] = rq.rshift[co];
    neg_mult[co] = prelu ? rq.neg_multiplier[co] : rq.multiplier[co];
    neg_shift[co] = prelu ? rq.neg_rshift[co] : rq.rshift[co];
  }
  std::memset(pad, static_cast<unsigned char>(static_cast<std::int8_t>(params.in_zero_point)),
              static_cast<std::size_t>(s.cin));

  PackedS8Conv2d p;
  p.shape = s;
  p.ukernel = &ukernel;
  p.blocks = l.blocks;
  p.tiles = l.tiles;
  p.kgroups = l.kgroups;
  p.weights = w;
  p.bias = bias;
  p.multiplier = mult;
  p.rshift = shift;
  p.neg_multiplier = neg_mult;
  p.neg_rshift = neg_shift;
  p.pad = pad;
  p.out_zero_point = rq.zero_point;
  p.qmin = s8_activation_qmin(rq, params.activation);
  p.qmax = rq.qmax;
  *out = p;
  return Status::ok();
}

S8Conv2dTasks s8_conv2d_tasks(const PackedS8Conv2d& packed, int threads) {
  S8Conv2dTasks t;
  if (threads <= 1 || packed.ukernel == nullptr) return t;
  const long long target = conv2d_task_target(packed.shape, packed.tiles, packed.blocks, threads,
                                              kTasksPerThread, kMinTaskMacs);
  // Pixels first: int8 weights are small, and every block of a tile shares its pointer table.
  t.tile_groups = static_cast<int>(std::min<long long>(packed.tiles, target));
  t.block_groups = static_cast<int>(
      std::min<long long>(packed.blocks, (target + t.tile_groups - 1) / t.tile_groups));
  return t;
}

std::size_t s8_conv2d_scratch_bytes(const PackedS8Conv2d& packed) {
  if (packed.ukernel == nullptr) return 0;
  const std::size_t taps = static_cast<std::size_t>(packed.shape.kh) * packed.shape.kw;
  return align64(taps * packed.ukernel->mr * sizeof(const std::int8_t*));
}

Status s8_conv2d_check_args(const PackedS8Conv2d& packed, const S8Conv2dArgs& args) {
  const Conv2dShape& s = packed.shape;
  if (packed.ukernel == nullptr) return failed_precondition("int8 conv2d: not packed");
  if (args.in == nullptr || args.out == nullptr) {
    return invalid_argument("int8 conv2d: input and output tensors are required");
  }
  if (args.in_pixel_stride < static_cast<std::size_t>(s.cin) ||
      args.out_pixel_stride < static_cast<std::size_t>(s.cout)) {
    return invalid_argument("int8 conv2d: pixel strides " + std::to_string(args.in_pixel_stride) +
                            " (in) and " + std::to_string(args.out_pixel_stride) +
                            " (out) must be at least cin " + std::to_string(s.cin) + " and cout " +
                            std::to_string(s.cout));
  }
  if (views_overlap(args.out, args.out_pixel_stride, s.cout, args.in, args.in_pixel_stride, s.cin,
                    static_cast<std::size_t>(s.out_h) * s.out_w,
                    static_cast<std::size_t>(s.in_h) * s.in_w)) {
    return invalid_argument("int8 conv2d: output overlaps the input");
  }
  return Status::ok();
}

}  // namespace panonav::kernels
