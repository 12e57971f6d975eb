// SPDX-License-Identifier: Apache-2.0
// The engine's program: a list of operators over tensors planned into one arena. Built once by
// the FreDSNet builder; executed by the engine with no allocation.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "kernels/f32_conv2d.hpp"
#include "kernels/f32_conv2d_packed.hpp"
#include "kernels/f32_pointwise.hpp"
#include "kernels/s8_conv2d.hpp"
#include "kernels/s8_pointwise.hpp"

namespace panonav::nn {

enum class DataType : std::uint8_t { kF32, kU8, kBytes, kS8 };

struct TensorDesc {
  std::string name;
  int h = 0, w = 0, c = 0;
  DataType type = DataType::kF32;
  std::size_t bytes = 0;
  int first_op = -1, last_op = -1;  // lifetime, filled after building
  bool keep_to_end = false;         // outputs read after run()
  std::size_t offset = 0;           // in the arena
  // An activation of the int8 graph (docs/QUANTISATION.md): int8 with these parameters, or,
  // in a calibration graph, fp32 and observed. Its name is its key in the file.
  bool quantised = false;
  float scale = 1.0f;
  std::int32_t zero_point = 0;
  std::string params_of;  // set if the parameters are another tensor's (max pooling's input)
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
  kS8Conv,      // int8 graph: Graph::s8convs[ConvOpParams::layer]
  kPreluAdd,    // out = PReLU(in) + in2 (FastFC's out_glo in the int8 graph)
  kQuantize,    // fp32 -> int8, at the end of a float island
  kDequantize,  // int8 -> fp32
  kResizeSum,   // out = sum_i alphas[i] * resize(inputs[i]) (the heads, decomposed graphs)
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

// An int8 convolution, weights OHWI until S8ConvRunner packs them; requantisation already
// derived from the scales (the file stores none).
struct S8ConvLayer {
  kernels::Conv2dShape shape;
  kernels::Activation activation = kernels::Activation::kNone;
  std::vector<std::int8_t> weights;
  std::vector<std::int32_t> bias;
  std::vector<std::int32_t> multiplier, rshift, neg_multiplier, neg_rshift;
  std::int32_t in_zero_point = 0, out_zero_point = 0;
  kernels::S8Conv2dParams params() const;
};

// How the quantiser (tools/quantize.py) must turn the fp32 tensors of one convolution into its
// int8 ones: written by calibration graphs, where the engine knows what each conv reads.
struct QuantConvInfo {
  std::string store;           // X: reads X.weight, writes X.qweight, X.wscale, X.bias_q
  std::string bias;            // fp32 bias tensor, "" if none
  std::string bn;              // BatchNorm prefix folded in, "" if none
  bool bn_scale_only = false;  // multiply by the BN scale, leave its shift to another conv
  std::string input;           // activation name of the input tensor (s_in)
  std::string group;           // convs of one group share their per-channel weight scales
  std::string output;          // activation name of the output tensor (s_out)
  std::string prelu;           // PReLU slope tensor, "" if none
};

// Each kind's parameters beyond its operands; kinds not listed have none. Both precisions'
// forms live side by side because a kind's precision is its operands', fixed when the engine
// binds the operator (docs/QUANTISATION.md, "The int8 engine graph").
struct ConvOpParams {  // kConv (Graph::convs), kS8Conv (Graph::s8convs)
  int layer = -1;
  TensorRef residual;  // fp32 epilogue: + residual_scale * residual
  float residual_scale = 1.0f;
  bool accumulate = false;  // fp32 epilogue: onto the output
};
struct ResizeOpParams {       // kResize
  kernels::ResizeParams f32;  // residual pointer resolved by the engine
  TensorRef residual;
  kernels::S8ResizeParams s8;
  std::vector<kernels::S8ResizeTap> taps;  // int8: out.w x-taps then out.h y-taps (engine)
};
struct FftOpParams {  // kFftForward, kFftInverse
  int plan = -1;      // index into Graph::fft_shapes
  int scratch = -1;   // tensor holding per-worker scratch (engine)
  std::size_t scratch_per_worker = 0;
};
struct AddOpParams {  // kAdd: out = in + alpha * in2, optionally ReLU
  float alpha = 1.0f;
  bool relu = false;
  kernels::S8AddParams s8;
};
struct PreluAddOpParams {  // kPreluAdd: out = PReLU(in) + in2
  std::vector<float> slopes;
  kernels::S8PreluAddParams s8;  // a_neg_multiplier resolved to s8_neg by the engine
  std::vector<std::int32_t> s8_neg;
};
struct ResizeSumOpParams {  // kResizeSum: out = sum_i alphas[i] * resize(inputs[i])
  std::vector<TensorRef> inputs;
  std::vector<float> alphas;
  kernels::S8ResizeSumParams s8;
  std::vector<kernels::S8ResizeTap> taps;  // int8: per input, out.w x-taps then out.h y-taps
};

struct Op {
  OpKind kind = OpKind::kConv;
  std::string name;
  TensorRef in, in2, out;
  std::uint64_t macs = 0;
  std::variant<std::monostate, ConvOpParams, ResizeOpParams, FftOpParams, AddOpParams,
               PreluAddOpParams, ResizeSumOpParams>
      params;

  template <typename P>
  P& as() {
    return std::get<P>(params);
  }
  template <typename P>
  const P& as() const {
    return std::get<P>(params);
  }
  template <typename P>
  const P* get_if() const {
    return std::get_if<P>(&params);
  }
};

struct Graph {
  std::vector<TensorDesc> tensors;
  std::vector<Op> ops;
  std::vector<ConvLayer> convs;
  std::vector<S8ConvLayer> s8convs;
  std::vector<QuantConvInfo> quant_convs;       // calibration graphs only
  std::vector<std::pair<int, int>> fft_shapes;  // (h, w) per plan
  int depth = -1, logits = -1, labels = -1;     // output tensors
  std::uint64_t total_macs() const;
};

}  // namespace panonav::nn
