// SPDX-License-Identifier: Apache-2.0
// The fast int8 convolution: weights packed once at start-up into caller-owned memory (input
// zero point folded into the bias), then run as independent tasks that each write a disjoint
// block of outputs. Same lifecycle as f32_conv2d.hpp:
//   const S8Conv2dUkernel* k = s8_conv2d_choose(shape, isa);              // start-up
//   std::size_t bytes = s8_conv2d_packed_bytes(shape, *k);                // start-up
//   s8_conv2d_pack(params, *k, span_of_bytes_64_aligned, &packed);        // start-up, may fail
//   S8Conv2dTasks tasks = s8_conv2d_tasks(packed, threads);               // start-up
//   std::size_t scratch = s8_conv2d_scratch_bytes(packed);                // per worker
//   s8_conv2d_check_args(packed, args);                                   // once per binding
//   pool.run(tasks.count(), [&](int t, int w) { s8_conv2d_run(packed, args, tasks, t, ...); });
//
// Exactness: every variant computes the reference's integers (int32 sums wrap modulo 2^32 in
// between, but s8_conv2d_check_range guarantees the final sum fits) and requantises with the
// same rounding, so the output bits equal s8_conv2d__scalar's for any ISA, task grid and
// thread count. Memory outside the out_h x out_w x cout view is never written; inputs are
// never read outside their channels.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "kernels/dispatch.hpp"
#include "kernels/s8_conv2d.hpp"
#include "panonav/status.hpp"

namespace panonav::kernels {

struct S8Conv2dMicroArgs;  // s8_conv2d_ukernel.hpp
using S8Conv2dUkernelFn = void (*)(const S8Conv2dMicroArgs&);

// One register-tile micro-kernel: mr output pixels x nr output channels. Lanes hold output
// channels; each step reduces `group` consecutive input channels per lane (4 for vpdpbusd and
// sdot, 2 for vpmaddwd, 1 for smlal). input_offset 128 means the kernel reads inputs as
// unsigned bytes (x + 128, vpdpbusd's u8 operand); packing folds the matching correction
// -(z + 128) * sum(w) into the bias.
struct S8Conv2dUkernel {
  const char* name;  // e.g. "s8_conv2d_ukernel_6x64c4__avx512vnni"
  Isa isa;
  IsaExtension extension;
  int mr;
  int nr;
  int lanes;  // output channels per vector
  int group;
  int input_offset;
  S8Conv2dUkernelFn fn;
};

// Every int8 micro-kernel compiled into this binary (usable here or not).
std::span<const S8Conv2dUkernel> s8_conv2d_ukernels();

// Whether this CPU can run `k` (its ISA and its extension).
bool s8_conv2d_ukernel_usable(const S8Conv2dUkernel& k);

// The micro-kernel for `shape` under the start-up ISA choice `isa`: one using an extension of
// that ISA if the CPU has it (VNNI, dot product), else a plain one of that ISA, else (AVX-512
// without VNNI) AVX2's, else the portable one. Never nullptr.
const S8Conv2dUkernel* s8_conv2d_choose(const Conv2dShape& shape, Isa isa);

// Packed weights plus everything the run needs, pointing into the buffer given to
// s8_conv2d_pack. A plain value: copy it freely while that buffer lives.
struct PackedS8Conv2d {
  Conv2dShape shape;
  const S8Conv2dUkernel* ukernel = nullptr;
  int blocks = 0;                        // ceil(cout / nr)
  int tiles = 0;                         // ceil(out_h * out_w / mr), along flattened output pixels
  int kgroups = 0;                       // ceil(cin / group)
  const std::int8_t* weights = nullptr;  // [block][tap][kgroup][nr][group], zero-padded
  const std::int32_t* bias = nullptr;    // [blocks * nr]: bias - (z + offset) * sum(w), wrapped
  // [blocks * nr] each; neg_* equal the positive ones unless the activation is PReLU.
  const std::int32_t* multiplier = nullptr;
  const std::int32_t* rshift = nullptr;
  const std::int32_t* neg_multiplier = nullptr;
  const std::int32_t* neg_rshift = nullptr;
  const std::int8_t* pad = nullptr;  // [cin] bytes of the input zero point: zero padding's input
  std::int32_t out_zero_point = 0;
  std::int32_t qmin = -128;  // ReLU already folded in
  std::int32_t qmax = 127;
};

// Bytes s8_conv2d_pack needs (0 if the shape is invalid).
std::size_t s8_conv2d_packed_bytes(const Conv2dShape& shape, const S8Conv2dUkernel& ukernel);

// Packs params into `dst` (64-byte aligned, at least s8_conv2d_packed_bytes long); `out` then
// points into `dst`. Fails on an invalid shape, missing arrays, zero points outside int8,
// multipliers or shifts outside s8_requant.hpp's ranges, a layer whose sums could overflow
// int32, an ukernel this CPU cannot run, or a short or misaligned buffer. Does not allocate.
Status s8_conv2d_pack(const S8Conv2dParams& params, const S8Conv2dUkernel& ukernel,
                      std::span<std::byte> dst, PackedS8Conv2d* out);

// Task grid, as F32Conv2dTasks: tile_groups x block_groups; any grid gives the same bits.
struct S8Conv2dTasks {
  int tile_groups = 1;
  int block_groups = 1;
  int count() const { return tile_groups * block_groups; }
};
S8Conv2dTasks s8_conv2d_tasks(const PackedS8Conv2d& packed, int threads);

// Bytes of scratch one worker needs for s8_conv2d_run (pointer-aligned).
std::size_t s8_conv2d_scratch_bytes(const PackedS8Conv2d& packed);

// Validates a binding: non-null pointers, pixel strides at least the channel counts, output
// not overlapping the input.
Status s8_conv2d_check_args(const PackedS8Conv2d& packed, const S8Conv2dArgs& args);

// Computes task `task` of the convolution. Never allocates, never fails: args must have
// passed s8_conv2d_check_args; `scratch` holds s8_conv2d_scratch_bytes(packed) bytes.
void s8_conv2d_run(const PackedS8Conv2d& packed, const S8Conv2dArgs& args,
                   const S8Conv2dTasks& tasks, int task, void* scratch);

}  // namespace panonav::kernels
