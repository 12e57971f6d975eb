// SPDX-License-Identifier: Apache-2.0
// The engine's program: a list of operators over tensors planned into one arena. Built once by
// the FreDSNet builder; executed by the engine with no allocation.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "kernels/conv2d.hpp"
#include "kernels/pointwise.hpp"

namespace panonav::nn {

enum class DataType : std::uint8_t { kF32, kU8, kBytes };

struct TensorDesc {
  std::string name;
  int h = 0, w = 0, c = 0;
  DataType type = DataType::kF32;
  std::size_t bytes = 0;
  int first_op = -1, last_op = -1;  // lifetime, filled after building
  bool keep_to_end = false;         // outputs read after run()
  std::size_t offset = 0;           // in the arena
};

// A channel slice [c_offset, c_offset + c) of a tensor: split and concat cost nothing.
struct TensorRef {
  int tensor = -1;
  int c_offset = 0;
  int c = 0;
  bool valid() const { return tensor >= 0; }
};

enum class OpKind : std::uint8_t {
  kNormalize,
  kConv,
  kMaxPool,
  kResize,
  kAdd,
  kFftForward,
  kFftInverse,
  kArgmax,
};
const char* op_kind_name(OpKind k);

// A convolution with BN folded in, weights in the reference OHWI layout until ConvRunner
// packs them (and releases these).
struct ConvLayer {
  kernels::Conv2dShape shape;
  kernels::Activation activation = kernels::Activation::kNone;
  kernels::ResidualMode residual_mode = kernels::ResidualMode::kNone;
  std::vector<float> weights, bias, slopes;
  kernels::Conv2dParams params() const;
};

struct Op {
  OpKind kind = OpKind::kConv;
  std::string name;
  TensorRef in, in2, out;
  TensorRef residual;
  float residual_scale = 1.0f;
  bool accumulate = false;
  int conv = -1;                 // index into Graph::convs
  kernels::ResizeParams resize;  // pointers resolved by the engine
  int fft_plan = -1;             // index into Graph::fft_shapes
  int scratch = -1;              // tensor holding per-worker scratch
  std::size_t scratch_per_worker = 0;
  std::uint64_t macs = 0;
};

struct Graph {
  std::vector<TensorDesc> tensors;
  std::vector<Op> ops;
  std::vector<ConvLayer> convs;
  std::vector<std::pair<int, int>> fft_shapes;  // (h, w) per plan
  int depth = -1, logits = -1, labels = -1;     // output tensors
  std::uint64_t total_macs() const;
};

}  // namespace panonav::nn
