// SPDX-License-Identifier: Apache-2.0
// What the FreDSNet block emitters share: the graph under construction, its tensors, and the
// binding of published weights (docs/MODEL_FORMAT.md) to convolution layers of either
// precision. The blocks themselves are in fredsnet_f32_blocks.cpp (fused fp32) and
// fredsnet_s8_blocks.cpp (decomposed: int8 and calibration); both are visitors of the one
// topology walk, model/fredsnet_topology.hpp.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "model/fredsnet_topology.hpp"
#include "nn/fredsnet_builder.hpp"
#include "nn/graph.hpp"
#include "nn/weight_reader.hpp"

namespace panonav::nn {

using Act = FredsnetAct;

// The fused graph's convolution epilogues (residual adds, accumulation into the output).
struct Epilogue {
  TensorRef residual;
  float residual_scale = 1.0f;
  kernels::ResidualMode mode = kernels::ResidualMode::kNone;
  bool accumulate = false;
};

// An fp32 convolution's weights in the engine's OHWI layout, BatchNorm already applied.
struct ConvWeights {
  std::vector<float> weights, bias;
};

// Where an fp32 convolution's weights come from, and how BatchNorm `bn` applies to them:
// folded whole, or (bn_scale_only) only its scale, when another conv carries the shift.
struct ConvSource {
  std::string weight, bias, bn;
  bool bn_scale_only = false;
  bool zero_bias = false;  // no bias tensor: zeros rather than none (the calibration graph's)
};

// How the quantiser finds an int8 conv's tensors: X.qweight / X.wscale / X.bias_q for X =
// store, and, calibrating, the fp32 bias and BN it derives them from (docs/QUANTISATION.md).
struct QSource {
  std::string store, bias, bn;
  bool bn_scale_only = false;
};

class GraphBuilder {
 public:
  GraphBuilder(const FredsnetConfig& cfg, const Model* model, GraphMode mode)
      : cfg_(cfg), w_(model), model_(model), mode_(mode) {}

  // A copy, not a reference: new_tensor() grows the vector and would leave a reference
  // dangling (AddressSanitizer found exactly that).
  struct Dims {
    int h, w, c;
  };
  Dims desc(TensorRef r) const {
    const TensorDesc& d = td(r);
    return {d.h, d.w, d.c};
  }
  const TensorDesc& td(TensorRef r) const { return g_.tensors[static_cast<std::size_t>(r.tensor)]; }
  // A convolution's output size along one axis, padding k / 2 on each side.
  static int conv_out(int size, int k, int stride) { return (size + 2 * (k / 2) - k) / stride + 1; }
  // The output dims of a k x k convolution of `in` to `out_c` channels.
  Dims conv_dims(TensorRef in, int k, int stride, int out_c) const {
    const Dims d = desc(in);
    return {conv_out(d.h, k, stride), conv_out(d.w, k, stride), out_c};
  }
  static TensorRef slice(TensorRef r, int offset, int count) {
    return TensorRef{r.tensor, r.c_offset + offset, count};
  }
  bool int8() const { return mode_ == GraphMode::kInt8; }
  bool quantised_weights() const { return int8() && w_.has_weights(); }
  std::string src() const { return model_ ? model_->source_name() : std::string("model"); }
  const FredsnetConfig& cfg() const { return cfg_; }
  const WeightReader& weights() const { return w_; }
  Graph& graph() { return g_; }

  TensorRef new_tensor(std::string name, int h, int w, int c, DataType type = DataType::kF32);
  // An activation of the int8 graph, int8 with the file's parameters or, calibrating, fp32.
  Result<TensorRef> act(const std::string& name, int h, int w, int c);
  static Op make_op(OpKind kind, std::string name, TensorRef in, TensorRef out, TensorRef in2 = {});
  // An operator without weights or parameters.
  void push_op(OpKind kind, std::string name, TensorRef in, TensorRef out, TensorRef in2 = {},
               int fft_plan = -1);
  // 3x3, stride 2, padding 1 max pooling of `in` into a new tensor `name`.
  TensorRef max_pool(const std::string& name, TensorRef in);
  // The FFT plan for (h, w), shared by every spectral block of that size.
  int fft_plan(int h, int w);

  // fp32 convolutions.
  Result<ConvWeights> read_conv(const ConvSource& s, int in_c, int out_c, int k) const;
  // FastFC's conv_ll + conv_gl with BN1 folded, as one conv over [loc | glo] of `h` + `h`.
  Result<ConvWeights> read_conv_ll_gl(const std::string& fastfc, int h) const;
  Status emit_conv(std::string name, TensorRef in, TensorRef out, int k, int stride,
                   kernels::Padding padding, ConvWeights w, Act act, std::vector<float> slopes,
                   const Epilogue& ep);
  Status conv(const std::string& name, const ConvSource& s, const std::string& prelu, TensorRef in,
              TensorRef out, int k, int stride, kernels::Padding padding, Act act,
              const Epilogue& ep = {});
  // The learned scalar of a head's i-th scale: the first is 1 (a head has no alphas.0).
  Result<float> head_alpha(const std::string& head, int i) const {
    if (i == 0) return 1.0f;
    return w_.read_scalar(head + ".alphas." + std::to_string(i));
  }
  // Spectra `s`'s midConv in the frequency domain: rfft2 of `a` (fp32), the 1x1 conv with BN
  // and PReLU over its real and imaginary parts. fp32 in every graph, the int8 one included
  // (its float island, docs/QUANTISATION.md); the caller transforms back.
  struct Spectrum {
    TensorRef mid;
    int plan;
  };
  Result<Spectrum> spectral_conv(const std::string& s, TensorRef a);
  void resize(const std::string& name, TensorRef in, TensorRef out, kernels::ResizeMode mode,
              float scale_factor, bool accumulate, float input_scale, TensorRef residual = {},
              float residual_scale = 1.0f);

  // The decomposed graphs' operators: int8 ones with requantisation derived from the file's
  // scales, or (calibrating) their fp32 forms recording what the quantiser needs.
  Status qconv(const std::string& name, const QSource& q, const std::string& prelu, TensorRef in,
               TensorRef out, int k, int stride, kernels::Padding padding, Act act);
  Status s8_layer(const std::string& name, TensorRef in, TensorRef out, int k, int stride,
                  kernels::Padding padding, Act act, std::vector<std::int8_t> ohwi,
                  const std::vector<float>& wscale, std::vector<std::int32_t> bias,
                  const std::vector<float>& slopes);
  Status add(const std::string& name, TensorRef a, TensorRef b, float alpha, bool relu,
             TensorRef out);
  Status prelu_add(const std::string& name, TensorRef a, std::vector<float> slopes, TensorRef b,
                   TensorRef out);
  Status q_resize(const std::string& name, TensorRef in, TensorRef out, kernels::ResizeMode mode,
                  float scale_factor);
  // Tensors the int8 graph keeps fp32 but whose entries the file may name (the depth head).
  void add_float_key(std::string name) { float_keys_.push_back(std::move(name)); }
  Status check_activation_names() const;

  // Marks the API's outputs, which live to the end of the run.
  Result<Graph> finish(TensorRef logits, TensorRef depth, TensorRef labels);

 private:
  kernels::Conv2dShape conv_shape(TensorRef in, int out_c, int k, int stride,
                                  kernels::Padding padding) const;

  const FredsnetConfig& cfg_;
  WeightReader w_;
  const Model* model_;
  GraphMode mode_;
  Graph g_;
  std::vector<std::string> float_keys_;
};

// What both visitors of the topology walk hold: the builder and, once finished, the graph.
class GraphNet {
 public:
  using Value = TensorRef;
  GraphNet(const FredsnetConfig& cfg, const Model* model, GraphMode mode)
      : b_(cfg, model, mode), cfg_(cfg) {}
  Graph take() { return std::move(graph_); }

 protected:
  GraphBuilder b_;
  const FredsnetConfig& cfg_;
  Graph graph_;
};

// The two visitors of the topology walk (fredsnet_f32_blocks.cpp, fredsnet_s8_blocks.cpp).
Result<Graph> build_fused_graph(const FredsnetConfig& cfg, const Model* model);
Result<Graph> build_decomposed_graph(const FredsnetConfig& cfg, const Model* model, GraphMode mode);

}  // namespace panonav::nn
