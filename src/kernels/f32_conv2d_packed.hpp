// SPDX-License-Identifier: Apache-2.0
// The fast fp32 convolution: weights packed once at start-up into caller-owned memory, then run
// as independent tasks that each write a disjoint block of outputs.
//
// Lifecycle (all sizes in bytes):
//   const F32Conv2dUkernel* k = f32_conv2d_choose(shape, isa);           // start-up
//   std::size_t bytes = f32_conv2d_packed_bytes(shape, *k);              // start-up
//   f32_conv2d_pack(params, *k, span_of_bytes_64_aligned, &packed);      // start-up, may fail
//   F32Conv2dTasks tasks = f32_conv2d_tasks(packed, threads);            // start-up
//   std::size_t scratch = f32_conv2d_scratch_bytes(packed);              // per worker
//   f32_conv2d_check_args(packed, args);                                 // once per binding
//   pool.run(tasks.count(), [&](int t, int w) {                          // per frame:
//     f32_conv2d_run(packed, args, tasks, t, scratch_of_worker[w]);      //   no allocation
//   });
//
// Determinism: each output element is computed by exactly one task with a sequence of
// operations fixed by the shape and the ukernel alone (tile grid and reduction chunks do not
// depend on the task grid), so the output bits are identical for every thread count, task
// grid and assignment of tasks to threads. Results agree with f32_conv2d__scalar to float
// rounding (the reduction is blocked into chunks and uses fused multiply-adds).
//
// Aliasing: `out` must not overlap `in` or `residual` (partial sums are kept in `out` between
// reduction chunks). Memory outside the out_h x out_w x cout view is never written.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "kernels/conv2d_shape.hpp"
#include "kernels/dispatch.hpp"
#include "panonav/status.hpp"

namespace panonav::kernels {

struct Conv2dParams;        // f32_conv2d.hpp
struct Conv2dArgs;          // f32_conv2d.hpp
struct F32Conv2dMicroArgs;  // f32_conv2d_ukernel.hpp  // f32_conv2d_ukernel.hpp
using F32Conv2dUkernelFn = void (*)(const F32Conv2dMicroArgs&);

// How a micro-kernel spreads its register tile over vector lanes.
enum class F32Conv2dUkernelKind : std::uint8_t {
  // Lanes hold output channels: one input value is broadcast against a row of nr weights.
  // The fast path for every layer with 16 or more output channels.
  kChannels,
  // Lanes hold input channels: per output channel a dot product, reduced across lanes once per
  // tile. For layers with very few output channels (a depth head's 1), where kChannels would
  // leave most lanes idle.
  kDot,
};

// One register-tile micro-kernel: mr output pixels x nr output channels, vectors of vw floats.
struct F32Conv2dUkernel {
  const char* name;  // e.g. "f32_conv2d_ukernel_6x64__avx512f"
  Isa isa;
  F32Conv2dUkernelKind kind;
  int mr;
  int nr;
  int vw;
  F32Conv2dUkernelFn fn;
};

// Every micro-kernel compiled into this binary (all ISAs of its architecture, usable or not).
std::span<const F32Conv2dUkernel> f32_conv2d_ukernels();

// The micro-kernel of `isa` expected to be fastest for `shape`, or nullptr if this binary has
// none for `isa`. Depends only on the shape and the ISA.
const F32Conv2dUkernel* f32_conv2d_choose(const Conv2dShape& shape, Isa isa);

// Packed weights plus everything the run needs, pointing into the caller's buffer given to
// f32_conv2d_pack. A plain value: copy it freely while that buffer lives.
struct PackedConv2d {
  Conv2dShape shape;
  Activation activation = Activation::kNone;
  ResidualMode residual_mode = ResidualMode::kNone;
  const F32Conv2dUkernel* ukernel = nullptr;
  int kc = 0;            // input channels per reduction chunk (fixed by shape and ukernel)
  int chunks = 0;        // ceil(cin / kc)
  int blocks = 0;        // ceil(cout / nr)
  int tiles = 0;         // ceil(out_h * out_w / mr); tiles run along flattened output pixels
  int group_blocks = 0;  // blocks a task sweeps together (their chunk panels fit in L2)
  // kChannels: [block][chunk][tap][ci][block's nr, padded to vw];
  // kDot: [block][tap][ci / vw][block's nr][vw], ci padded to vw (one chunk).
  const float* weights = nullptr;
  const float* bias = nullptr;    // [blocks * nr], zero-padded
  const float* slopes = nullptr;  // [blocks * nr] when activation == kPrelu
  const float* zeros = nullptr;   // [cin] zeros: the input of every zero-padding tap
};

// Rejects shapes the packed path cannot run (non-positive sizes, out_h/out_w inconsistent with
// in, kernel, stride and pad, sizes beyond 2^20).
Status f32_conv2d_check_shape(const Conv2dShape& shape);

// Bytes f32_conv2d_pack needs for `shape` with `ukernel` (0 if the shape is invalid).
std::size_t f32_conv2d_packed_bytes(const Conv2dShape& shape, const F32Conv2dUkernel& ukernel);

// Packs params (OHWI weights, bias, PReLU slopes) into `dst`, which must be 64-byte aligned and
// at least f32_conv2d_packed_bytes long; `out` then points into `dst`. Reads params' arrays
// only during the call. Fails on an invalid shape, missing weights or slopes, an ukernel for
// an ISA this CPU cannot run, or a short or misaligned buffer. Does not allocate.
Status f32_conv2d_pack(const Conv2dParams& params, const F32Conv2dUkernel& ukernel,
                       std::span<std::byte> dst, PackedConv2d* out);

// The task grid: tile_groups ranges of pixel tiles x block_groups ranges of cout blocks.
struct F32Conv2dTasks {
  int tile_groups = 1;
  int block_groups = 1;
  int count() const { return tile_groups * block_groups; }
};

// A grid with enough tasks to balance `threads` workers that take tasks dynamically (one task
// when threads <= 1). Any grid with 1 <= groups <= tiles / blocks is valid and gives the same
// bits; this only chooses a good one.
F32Conv2dTasks f32_conv2d_tasks(const PackedConv2d& packed, int threads);

// Bytes of scratch one worker needs for f32_conv2d_run (pointer-aligned, 8 bytes suffice).
std::size_t f32_conv2d_scratch_bytes(const PackedConv2d& packed);

// Validates a binding of tensors against packed: non-null pointers, pixel strides at least the
// channel counts, a residual exactly when residual_mode needs one.
Status f32_conv2d_check_args(const PackedConv2d& packed, const Conv2dArgs& args);

// Computes task `task` (0 <= task < tasks.count()) of the convolution. Never allocates, never
// fails: args must have passed f32_conv2d_check_args. `scratch` holds
// f32_conv2d_scratch_bytes(packed) bytes owned by the calling worker for the duration.
void f32_conv2d_run(const PackedConv2d& packed, const Conv2dArgs& args, const F32Conv2dTasks& tasks,
                    int task, void* scratch);

}  // namespace panonav::kernels
