// SPDX-License-Identifier: Apache-2.0
// One convolution layer ready to run: its weights packed once for the chosen ISA, its work
// split into tasks that partition the output (never the reduction), so any thread count gives
// the same bits.
#pragma once

#include <string>

#include "base/aligned_buffer.hpp"
#include "base/thread_pool.hpp"
#include "kernels/conv2d.hpp"
#include "kernels/dispatch.hpp"
#include "kernels/f32_conv2d.hpp"
#include "kernels/s8_conv2d_packed.hpp"
#include "nn/graph.hpp"
#include "panonav/status.hpp"

namespace panonav::nn {

class ConvRunner {
 public:
  // Packs `layer` for `isa` and releases its reference weights, which the packed form
  // replaces.
  static Result<ConvRunner> create(ConvLayer& layer, kernels::Isa isa, int threads);
  static std::size_t packed_bytes(const ConvLayer& layer, kernels::Isa isa);

  // Per frame: no allocation. args must match the layer (checked once by bind()).
  void run(const kernels::Conv2dArgs& args, ThreadPool& pool) const;
  Status check(const kernels::Conv2dArgs& args) const;
  std::size_t weight_bytes() const { return packed_storage_.size(); }
  const char* ukernel_name() const { return packed_.ukernel->name; }

 private:
  AlignedBuffer packed_storage_;
  AlignedBuffer scratch_;
  std::size_t scratch_per_worker_ = 0;
  kernels::PackedConv2d packed_;
  kernels::F32Conv2dTasks tasks_;
};

// The int8 counterpart: packed once by s8_conv2d_pack (zero point folded into the bias).
class S8ConvRunner {
 public:
  static Result<S8ConvRunner> create(S8ConvLayer& layer, kernels::Isa isa, int threads);
  static std::size_t packed_bytes(const S8ConvLayer& layer, kernels::Isa isa);

  void run(const kernels::S8Conv2dArgs& args, ThreadPool& pool) const;
  Status check(const kernels::S8Conv2dArgs& args) const;
  std::size_t weight_bytes() const { return packed_storage_.size(); }
  const char* ukernel_name() const { return packed_.ukernel->name; }

 private:
  AlignedBuffer packed_storage_;
  AlignedBuffer scratch_;
  std::size_t scratch_per_worker_ = 0;
  kernels::PackedS8Conv2d packed_;
  kernels::S8Conv2dTasks tasks_;
};

// The ISA named by options ("" = best for this CPU, or PANONAV_ISA), or why it cannot be used.
Result<kernels::Isa> choose_isa(const std::string& name);

}  // namespace panonav::nn
