// SPDX-License-Identifier: Apache-2.0
// One convolution layer ready to run: its weights packed once for the chosen ISA, its work
// split into tasks that partition the output (never the reduction), so any thread count gives
// the same bits.
#pragma once

#include <string>

#include "base/thread_pool.hpp"
#include "kernels/conv2d.hpp"
#include "nn/graph.hpp"
#include "panonav/engine.hpp"
#include "panonav/status.hpp"

namespace panonav::nn {

class ConvRunner {
 public:
  // Packs `layer` (and releases its reference weights when the packed form replaces them).
  static Result<ConvRunner> create(ConvLayer& layer, const EngineOptions& options);
  static std::size_t packed_bytes(const ConvLayer& layer, const std::string& isa);

  void run(const kernels::Conv2dArgs& args, ThreadPool& pool) const;
  std::size_t weight_bytes() const { return weight_bytes_; }
  const char* isa_name() const { return "scalar"; }

 private:
  const ConvLayer* layer_ = nullptr;
  kernels::Conv2dParams params_;
  std::size_t weight_bytes_ = 0;
};

}  // namespace panonav::nn
