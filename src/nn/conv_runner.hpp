// SPDX-License-Identifier: Apache-2.0
// One convolution layer ready to run: its weights packed once for the chosen ISA, its work
// split into tasks that partition the output (never the reduction), so any thread count gives
// the same bits. fp32 and int8 layers share the runner; only the kernel family differs.
#pragma once

#include <optional>
#include <string>

#include "base/aligned_buffer.hpp"
#include "base/thread_pool.hpp"
#include "kernels/dispatch.hpp"
#include "kernels/f32_conv2d.hpp"
#include "kernels/f32_conv2d_packed.hpp"
#include "kernels/s8_conv2d_packed.hpp"
#include "nn/graph.hpp"
#include "panonav/status.hpp"

namespace panonav::nn {

// The kernel families, as types; their functions are bound in conv_runner.cpp.
struct F32ConvFamily {
  using Layer = ConvLayer;
  using Args = kernels::Conv2dArgs;
  using Packed = kernels::PackedConv2d;
  using Tasks = kernels::F32Conv2dTasks;
};
struct S8ConvFamily {
  using Layer = S8ConvLayer;
  using Args = kernels::S8Conv2dArgs;
  using Packed = kernels::PackedS8Conv2d;
  using Tasks = kernels::S8Conv2dTasks;
};

template <typename Family>
class PackedConvRunner {
 public:
  using Layer = typename Family::Layer;
  using Args = typename Family::Args;

  // Packs `layer` for `isa` and releases its reference weights, which the packed form
  // replaces.
  static Result<PackedConvRunner> create(Layer& layer, kernels::Isa isa, int threads);
  static std::size_t packed_bytes(const Layer& layer, kernels::Isa isa);

  // Per frame: no allocation. args must match the layer (checked once by check()).
  void run(const Args& args, ThreadPool& pool) const;
  Status check(const Args& args) const;
  std::size_t weight_bytes() const { return packed_storage_.size(); }
  const char* ukernel_name() const { return packed_.ukernel->name; }

 private:
  AlignedBuffer packed_storage_;
  AlignedBuffer scratch_;
  std::size_t scratch_per_worker_ = 0;
  typename Family::Packed packed_;
  typename Family::Tasks tasks_;
};

using ConvRunner = PackedConvRunner<F32ConvFamily>;
using S8ConvRunner = PackedConvRunner<S8ConvFamily>;
extern template class PackedConvRunner<F32ConvFamily>;
extern template class PackedConvRunner<S8ConvFamily>;

// The ISA the options ask for (unset: PANONAV_ISA, else the best for this CPU), or why it
// cannot be used.
Result<kernels::Isa> choose_isa(std::optional<Isa> requested);

}  // namespace panonav::nn
