// SPDX-License-Identifier: Apache-2.0
#include "nn/conv_runner.hpp"

#include <algorithm>

namespace panonav::nn {

Result<ConvRunner> ConvRunner::create(ConvLayer& layer, const EngineOptions&) {
  ConvRunner r;
  r.layer_ = &layer;
  r.params_ = layer.params();
  r.weight_bytes_ =
      (layer.weights.size() + layer.bias.size() + layer.slopes.size()) * sizeof(float);
  return r;
}

std::size_t ConvRunner::packed_bytes(const ConvLayer& layer, const std::string&) {
  const auto& s = layer.shape;
  return static_cast<std::size_t>(s.cout) * s.kh * s.kw * s.cin * sizeof(float);
}

void ConvRunner::run(const kernels::Conv2dArgs& args, ThreadPool& pool) const {
  const int rows = params_.shape.out_h;
  const int tasks = std::min(rows, pool.threads() * 4);
  pool.run(tasks, [&](int t, int) {
    const int b = static_cast<int>(static_cast<long long>(rows) * t / tasks);
    const int e = static_cast<int>(static_cast<long long>(rows) * (t + 1) / tasks);
    kernels::f32_conv2d__scalar(params_, args, b, e);
  });
}

}  // namespace panonav::nn
