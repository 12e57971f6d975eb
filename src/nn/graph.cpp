// SPDX-License-Identifier: Apache-2.0
#include "nn/graph.hpp"

namespace panonav::nn {

const char* op_kind_name(OpKind k) {
  switch (k) {
    case OpKind::kNormalize:
      return "normalize";
    case OpKind::kConv:
      return "conv";
    case OpKind::kMaxPool:
      return "maxpool";
    case OpKind::kResize:
      return "resize";
    case OpKind::kAdd:
      return "add";
    case OpKind::kFftForward:
      return "rfft2";
    case OpKind::kFftInverse:
      return "irfft2";
    case OpKind::kArgmax:
      return "argmax";
  }
  return "?";
}

kernels::Conv2dParams ConvLayer::params() const {
  kernels::Conv2dParams p;
  p.shape = shape;
  p.weights = weights.data();
  p.bias = bias.empty() ? nullptr : bias.data();
  p.activation = activation;
  p.prelu_slopes = slopes.empty() ? nullptr : slopes.data();
  p.residual_mode = residual_mode;
  return p;
}

std::uint64_t Graph::total_macs() const {
  std::uint64_t sum = 0;
  for (const auto& op : ops) sum += op.macs;
  return sum;
}

}  // namespace panonav::nn
