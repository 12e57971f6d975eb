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
    case OpKind::kS8Conv:
      return "s8conv";
    case OpKind::kPreluAdd:
      return "prelu_add";
    case OpKind::kQuantize:
      return "quantize";
    case OpKind::kDequantize:
      return "dequantize";
    case OpKind::kResizeSum:
      return "resize_sum";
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

kernels::S8Conv2dParams S8ConvLayer::params() const {
  kernels::S8Conv2dParams p;
  p.shape = shape;
  p.weights = weights.data();
  p.bias = bias.data();
  p.in_zero_point = in_zero_point;
  p.activation = activation;
  p.requant.multiplier = multiplier.data();
  p.requant.rshift = rshift.data();
  p.requant.neg_multiplier = neg_multiplier.data();
  p.requant.neg_rshift = neg_rshift.data();
  p.requant.zero_point = out_zero_point;
  return p;
}

std::uint64_t Graph::total_macs() const {
  std::uint64_t sum = 0;
  for (const auto& op : ops) sum += op.macs;
  return sum;
}

}  // namespace panonav::nn
