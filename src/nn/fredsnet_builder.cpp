// SPDX-License-Identifier: Apache-2.0
#include "nn/fredsnet_builder.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>

#include "kernels/s8_pointwise.hpp"
#include "kernels/s8_requant.hpp"
#include "nn/weight_reader.hpp"

namespace panonav::nn {
namespace {

using kernels::Activation;
using kernels::Padding;
using kernels::ResidualMode;

enum class Act { kNone, kRelu, kPrelu };

struct Epilogue {
  TensorRef residual;
  float residual_scale = 1.0f;
  ResidualMode mode = ResidualMode::kNone;
  bool accumulate = false;
};

class Builder {
 public:
  Builder(const FredsnetConfig& cfg, const Model* model, GraphMode mode)
      : cfg_(cfg), w_(model), model_(model), mode_(mode) {}

  Result<Graph> build();
  Result<Graph> build_decomposed();

 private:
  // A copy, not a reference: new_tensor() grows the vector and would leave a reference
  // dangling (AddressSanitizer found exactly that).
  struct Dims {
    int h, w, c;
  };
  Dims desc(TensorRef r) const {
    const TensorDesc& d = g_.tensors[static_cast<std::size_t>(r.tensor)];
    return {d.h, d.w, d.c};
  }

  TensorRef new_tensor(std::string name, int h, int w, int c, DataType type = DataType::kF32) {
    TensorDesc d;
    d.name = std::move(name);
    d.h = h;
    d.w = w;
    d.c = c;
    d.type = type;
    const std::size_t elems =
        static_cast<std::size_t>(h) * static_cast<std::size_t>(w) * static_cast<std::size_t>(c);
    d.bytes = (type == DataType::kU8 || type == DataType::kS8) ? elems : elems * sizeof(float);
    g_.tensors.push_back(std::move(d));
    return TensorRef{static_cast<int>(g_.tensors.size() - 1), 0, c};
  }

  // An operator without weights; conv and resize carry more and are built by their helpers.
  void push_op(OpKind kind, std::string name, TensorRef in, TensorRef out, TensorRef in2 = {},
               int fft_plan = -1) {
    Op op;
    op.kind = kind;
    op.name = std::move(name);
    op.in = in;
    op.in2 = in2;
    op.out = out;
    op.fft_plan = fft_plan;
    g_.ops.push_back(std::move(op));
  }

  static TensorRef slice(TensorRef r, int offset, int count) {
    return TensorRef{r.tensor, r.c_offset + offset, count};
  }

  // A convolution from already-laid-out OHWI weights and bias; writes into `out`.
  Status emit_conv(std::string name, TensorRef in, TensorRef out, int k, int stride,
                   Padding padding, std::vector<float> weights, std::vector<float> bias, Act act,
                   std::vector<float> slopes, const Epilogue& ep);

  // Reads `wname` (OIHW, with optional bias `bname`), folds BN `bn` if non-empty.
  Status conv(const std::string& name, const std::string& wname, const std::string& bname,
              const std::string& bn, const std::string& prelu, TensorRef in, TensorRef out, int k,
              int stride, Padding padding, Act act, const Epilogue& ep = {});

  Result<TensorRef> circ_conv(const std::string& p, TensorRef in, int out_c, int k, bool bn,
                              Act act, const Epilogue& ep = {}, TensorRef out = {});
  Result<TensorRef> wconv(const std::string& p, TensorRef in, int out_c, Act act,
                          const Epilogue& ep = {}, TensorRef out = {});
  Result<TensorRef> fourier_block(const std::string& p, TensorRef in);
  Status spectra(const std::string& p, TensorRef glo, TensorRef loc_conv_out);
  Result<TensorRef> resnet_block(const std::string& p, TensorRef in, int planes, int stride);
  Result<std::array<TensorRef, 4>> backbone(TensorRef x);

  TensorRef resize(const std::string& name, TensorRef in, TensorRef out, kernels::ResizeMode mode,
                   float scale_factor, bool accumulate, float input_scale, TensorRef residual = {},
                   float residual_scale = 1.0f);
  TensorRef down(const std::string& name, TensorRef in);

  // The int8 and calibration graphs (decomposed: no fused epilogues).
  bool decomposed() const { return mode_ != GraphMode::kFp32; }
  bool int8() const { return mode_ == GraphMode::kInt8; }
  std::string src() const { return model_ ? model_->source_name() : std::string("model"); }
  const TensorDesc& td(TensorRef r) const { return g_.tensors[static_cast<std::size_t>(r.tensor)]; }
  // An activation of the int8 graph, int8 with the file's parameters or, calibrating, fp32.
  Result<TensorRef> act(const std::string& name, int h, int w, int c);
  struct QSource {
    std::string store, bias, bn;
    bool bn_scale_only = false;
  };
  Status qconv(const std::string& name, const QSource& q, const std::string& prelu, TensorRef in,
               TensorRef out, int k, int stride, Padding padding, Act act);
  Status s8_layer(const std::string& name, TensorRef in, TensorRef out, int k, int stride,
                  Padding padding, Act act, std::vector<std::int8_t> ohwi,
                  const std::vector<float>& wscale, std::vector<std::int32_t> bias,
                  const std::vector<float>& slopes);
  Status add(const std::string& name, TensorRef a, TensorRef b, float alpha, bool relu,
             TensorRef out);
  Status prelu_add(const std::string& name, TensorRef a, std::vector<float> slopes, TensorRef b,
                   TensorRef out);
  Status q_resize(const std::string& name, TensorRef in, TensorRef out, kernels::ResizeMode mode,
                  float scale_factor);
  Result<TensorRef> q_circ_conv(const std::string& p, TensorRef in, int out_c, int k, bool bn,
                                Act act, const std::string& out_name = "");
  Result<TensorRef> q_wconv(const std::string& p, TensorRef in, int out_c, Act act,
                            TensorRef residual = {}, float alpha = 1.0f);
  Result<TensorRef> q_fourier_block(const std::string& p, TensorRef in);
  Result<TensorRef> q_resnet_block(const std::string& p, TensorRef in, int planes, int stride);
  Status check_activation_names() const;
  Result<TensorRef> float_depth_head(std::span<const TensorRef> inputs);
  std::vector<std::string> float_keys_;  // file entries of tensors kept fp32 (depth head)

  const FredsnetConfig& cfg_;
  WeightReader w_;
  const Model* model_;
  GraphMode mode_;
  Graph g_;
};

Result<TensorRef> Builder::act(const std::string& name, int h, int w, int c) {
  for (const TensorDesc& d : g_.tensors) {
    if (d.name == name) return internal_error("int8 graph: two tensors named '" + name + "'");
  }
  TensorRef r = new_tensor(name, h, w, c, int8() ? DataType::kS8 : DataType::kF32);
  TensorDesc& d = g_.tensors.back();
  d.quantised = true;
  if (int8() && w_.has_weights()) {
    const ActivationQuant* a = cfg_.quantisation.find(name);
    if (a == nullptr) {
      return not_found(src() + ": quantisation.activations has no entry for tensor '" + name + "'");
    }
    d.scale = a->scale;
    d.zero_point = a->zero_point;
  }
  return r;
}

Status Builder::check_activation_names() const {
  if (!int8() || !w_.has_weights()) return Status::ok();
  for (const ActivationQuant& a : cfg_.quantisation.activations) {
    bool found = false;
    for (const TensorDesc& d : g_.tensors) found = found || (d.quantised && d.name == a.name);
    for (const std::string& k : float_keys_) found = found || k == a.name;
    if (!found) {
      return invalid_argument(src() + ": quantisation.activations names '" + a.name +
                              "', which is not an int8 tensor of this graph");
    }
  }
  return Status::ok();
}

namespace {

std::vector<std::int8_t> oihw_to_ohwi_s8(const std::vector<std::int8_t>& w, int o, int i, int k) {
  std::vector<std::int8_t> out(w.size());
  for (int a = 0; a < o; ++a)
    for (int b = 0; b < i; ++b)
      for (int t = 0; t < k * k; ++t)
        out[(static_cast<std::size_t>(a) * k * k + t) * i + b] =
            w[(static_cast<std::size_t>(a) * i + b) * k * k + t];
  return out;
}

}  // namespace

Status Builder::s8_layer(const std::string& name, TensorRef in, TensorRef out, int k, int stride,
                         Padding padding, Act act, std::vector<std::int8_t> ohwi,
                         const std::vector<float>& wscale, std::vector<std::int32_t> bias,
                         const std::vector<float>& slopes) {
  const Dims di = desc(in);
  S8ConvLayer layer;
  layer.shape.in_h = di.h;
  layer.shape.in_w = di.w;
  layer.shape.cin = in.c;
  layer.shape.kh = layer.shape.kw = k;
  layer.shape.stride = stride;
  layer.shape.pad = k / 2;
  layer.shape.padding = padding;
  layer.shape.out_h = (di.h + 2 * layer.shape.pad - k) / stride + 1;
  layer.shape.out_w = (di.w + 2 * layer.shape.pad - k) / stride + 1;
  layer.shape.cout = out.c;
  layer.activation = act == Act::kNone   ? Activation::kNone
                     : act == Act::kRelu ? Activation::kRelu
                                         : Activation::kPrelu;
  layer.weights = std::move(ohwi);
  layer.bias = std::move(bias);
  const TensorDesc& ti = td(in);
  const TensorDesc& to = td(out);
  layer.in_zero_point = ti.zero_point;
  layer.out_zero_point = to.zero_point;
  const auto n = static_cast<std::size_t>(out.c);
  layer.multiplier.assign(n, 0);
  layer.rshift.assign(n, kernels::kS8MinConvShift);
  layer.neg_multiplier.assign(n, 0);
  layer.neg_rshift.assign(n, kernels::kS8MinConvShift);
  if (w_.has_weights()) {
    for (std::size_t c = 0; c < n; ++c) {
      if (!(wscale[c] > 0.0f) || !std::isfinite(wscale[c])) {
        return invalid_argument(src() + ": tensor '" + name + ".wscale' [" + std::to_string(c) +
                                "] is " + std::to_string(wscale[c]) +
                                ", expected a positive finite scale");
      }
      const double real =
          static_cast<double>(ti.scale) * static_cast<double>(wscale[c]) / double(to.scale);
      Result<kernels::S8Multiplier> m = kernels::s8_conv_multiplier(real);
      if (!m.is_ok()) {
        return invalid_argument(src() + ": convolution '" + name + "' into tensor '" + to.name +
                                "', channel " + std::to_string(c) + ": " + m.status().message());
      }
      layer.multiplier[c] = m->multiplier;
      layer.rshift[c] = m->rshift;
      layer.neg_multiplier[c] = m->multiplier;
      layer.neg_rshift[c] = m->rshift;
      if (act == Act::kPrelu) {
        Result<kernels::S8Multiplier> mn =
            kernels::s8_conv_multiplier(real * static_cast<double>(slopes[c]));
        if (!mn.is_ok()) {
          return invalid_argument(src() + ": convolution '" + name + "' PReLU slope, channel " +
                                  std::to_string(c) + ": " + mn.status().message());
        }
        layer.neg_multiplier[c] = mn->multiplier;
        layer.neg_rshift[c] = mn->rshift;
      }
    }
    const Status range = kernels::s8_conv2d_check_range(layer.params());
    if (!range.is_ok()) {
      return invalid_argument(src() + ": convolution '" + name + "': " + range.message());
    }
  }
  Op op;
  op.kind = OpKind::kS8Conv;
  op.name = name;
  op.in = in;
  op.out = out;
  op.conv = static_cast<int>(g_.s8convs.size());
  op.macs = static_cast<std::uint64_t>(layer.shape.out_h) * layer.shape.out_w * layer.shape.cout *
            layer.shape.cin * k * k;
  g_.s8convs.push_back(std::move(layer));
  g_.ops.push_back(std::move(op));
  return Status::ok();
}

Status Builder::qconv(const std::string& name, const QSource& q, const std::string& prelu,
                      TensorRef in, TensorRef out, int k, int stride, Padding padding, Act act) {
  const auto n = static_cast<std::size_t>(out.c) * in.c * k * k;
  const auto co = static_cast<std::size_t>(out.c);
  std::vector<float> slopes;
  if (act == Act::kPrelu) {
    PANONAV_ASSIGN_OR_RETURN(slopes, w_.read(prelu, co));
  }
  if (int8()) {
    PANONAV_ASSIGN_OR_RETURN(std::vector<std::int8_t> oihw, w_.read_i8(q.store + ".qweight", n));
    PANONAV_ASSIGN_OR_RETURN(std::vector<float> wscale, w_.read(q.store + ".wscale", co));
    PANONAV_ASSIGN_OR_RETURN(std::vector<std::int32_t> bias, w_.read_i32(q.store + ".bias_q", co));
    return s8_layer(name, in, out, k, stride, padding, act, oihw_to_ohwi_s8(oihw, out.c, in.c, k),
                    wscale, std::move(bias), slopes);
  }
  PANONAV_ASSIGN_OR_RETURN(std::vector<float> oihw, w_.read(q.store + ".weight", n));
  std::vector<float> weights = WeightReader::oihw_to_ohwi(oihw, out.c, in.c, k, k);
  std::vector<float> bias;
  if (!q.bias.empty()) {
    PANONAV_ASSIGN_OR_RETURN(bias, w_.read(q.bias, co));
  } else {
    bias.assign(co, 0.0f);
  }
  if (!q.bn.empty() && q.bn_scale_only) {
    std::vector<double> scale, shift;
    PANONAV_RETURN_IF_ERROR(w_.batch_norm_affine(q.bn, out.c, scale, shift));
    WeightReader::scale_conv(scale, nullptr, weights, bias);
  } else if (!q.bn.empty()) {
    PANONAV_RETURN_IF_ERROR(w_.fold_batch_norm(q.bn, out.c, weights, bias));
  }
  const std::string input = td(in).params_of.empty() ? td(in).name : td(in).params_of;
  g_.quant_convs.push_back(QuantConvInfo{q.store, q.bias, q.bn, q.bn_scale_only, input, "",
                                         td(out).name, act == Act::kPrelu ? prelu : ""});
  return emit_conv(name, in, out, k, stride, padding, std::move(weights), std::move(bias), act,
                   std::move(slopes), {});
}

Status Builder::add(const std::string& name, TensorRef a, TensorRef b, float alpha, bool relu,
                    TensorRef out) {
  Op op;
  op.kind = OpKind::kAdd;
  op.name = name;
  op.in = a;
  op.in2 = b;
  op.out = out;
  op.alpha = alpha;
  op.relu = relu;
  if (int8() && w_.has_weights()) {
    const TensorDesc &ta = td(a), &tb = td(b), &to = td(out);
    Result<kernels::S8AddMultipliers> m = kernels::s8_add_multipliers(
        double(ta.scale) / double(to.scale), double(alpha) * double(tb.scale) / double(to.scale));
    if (!m.is_ok()) {
      return invalid_argument(src() + ": add '" + name + "' into tensor '" + to.name +
                              "': " + m.status().message());
    }
    op.s8add.a_zero_point = ta.zero_point;
    op.s8add.b_zero_point = tb.zero_point;
    op.s8add.a_multiplier = m->a_multiplier;
    op.s8add.b_multiplier = m->b_multiplier;
    op.s8add.rshift = m->rshift;
    op.s8add.out_zero_point = to.zero_point;
    op.s8add.qmin = relu ? std::max(-128, to.zero_point) : -128;
  }
  g_.ops.push_back(std::move(op));
  return Status::ok();
}

Status Builder::prelu_add(const std::string& name, TensorRef a, std::vector<float> slopes,
                          TensorRef b, TensorRef out) {
  Op op;
  op.kind = OpKind::kPreluAdd;
  op.name = name;
  op.in = a;
  op.in2 = b;
  op.out = out;
  if (int8() && w_.has_weights()) {
    const TensorDesc &ta = td(a), &tb = td(b), &to = td(out);
    op.s8_neg.assign(slopes.size(), 0);
    const Status st = kernels::s8_prelu_add_params(
        ta.scale, ta.zero_point, slopes.data(), static_cast<int>(slopes.size()), tb.scale,
        tb.zero_point, to.scale, to.zero_point, op.s8_neg.data(), &op.s8prelu);
    if (!st.is_ok()) {
      return invalid_argument(src() + ": PReLU add '" + name + "' into tensor '" + to.name +
                              "': " + st.message());
    }
  }
  op.slopes = std::move(slopes);
  g_.ops.push_back(std::move(op));
  return Status::ok();
}

Status Builder::q_resize(const std::string& name, TensorRef in, TensorRef out,
                         kernels::ResizeMode mode, float scale_factor) {
  resize(name, in, out, mode, scale_factor, false, 1.0f);
  if (int8() && w_.has_weights()) {
    const TensorDesc &ti = td(in), &to = td(out);
    const Status st = kernels::s8_resize_params(mode, scale_factor, ti.scale, ti.zero_point,
                                                to.scale, to.zero_point, &g_.ops.back().s8resize);
    if (!st.is_ok()) {
      return invalid_argument(src() + ": resize '" + name + "' into tensor '" + to.name +
                              "': " + st.message());
    }
  } else {
    g_.ops.back().s8resize.mode = mode;
    g_.ops.back().s8resize.scale_factor = scale_factor;
  }
  return Status::ok();
}

Result<TensorRef> Builder::q_circ_conv(const std::string& p, TensorRef in, int out_c, int k,
                                       bool bn, Act act, const std::string& out_name) {
  const Dims di = desc(in);
  PANONAV_ASSIGN_OR_RETURN(TensorRef out,
                           this->act(out_name.empty() ? p : out_name, di.h, di.w, out_c));
  PANONAV_RETURN_IF_ERROR(qconv(p, QSource{p + ".Conv", p + ".Conv.bias", bn ? p + ".bn" : ""},
                                p + ".prelu.weight", in, out, k, 1, Padding::kCircular, act));
  return out;
}

Result<TensorRef> Builder::q_wconv(const std::string& p, TensorRef in, int out_c, Act act,
                                   TensorRef residual, float alpha) {
  const int q = in.c / 4;
  PANONAV_ASSIGN_OR_RETURN(TensorRef a, q_circ_conv(p + ".layer1.0", in, q, 1, true, act));
  PANONAV_ASSIGN_OR_RETURN(TensorRef b, q_circ_conv(p + ".layer1.2", a, q, 3, true, act));
  PANONAV_ASSIGN_OR_RETURN(TensorRef c, q_circ_conv(p + ".layer1.4", b, out_c, 1, true, act));
  if (!residual.valid()) return c;
  const Dims dc = desc(c);
  PANONAV_ASSIGN_OR_RETURN(TensorRef sum, this->act(p + ".add", dc.h, dc.w, out_c));
  PANONAV_RETURN_IF_ERROR(add(p + ".add", c, residual, alpha, false, sum));
  return sum;
}

Result<TensorRef> Builder::q_resnet_block(const std::string& p, TensorRef in, int planes,
                                          int stride) {
  const Dims di = desc(in);
  const bool bottleneck = cfg_.backbone == Backbone::kResNet50;
  const int out_c = planes * cfg_.expansion();
  const int oh = (di.h + 2 - 3) / stride + 1;
  const int ow = (di.w + 2 - 3) / stride + 1;
  TensorRef identity = in;
  if (stride != 1 || in.c != out_c) {
    PANONAV_ASSIGN_OR_RETURN(identity, act(p + ".downsample", oh, ow, out_c));
    PANONAV_RETURN_IF_ERROR(qconv(p + ".downsample",
                                  QSource{p + ".downsample.0", "", p + ".downsample.1"}, "", in,
                                  identity, 1, stride, Padding::kZero, Act::kNone));
  }
  TensorRef last;
  if (bottleneck) {
    PANONAV_ASSIGN_OR_RETURN(TensorRef a, act(p + ".conv1", di.h, di.w, planes));
    PANONAV_RETURN_IF_ERROR(qconv(p + ".conv1", QSource{p + ".conv1", "", p + ".bn1"}, "", in, a, 1,
                                  1, Padding::kZero, Act::kRelu));
    PANONAV_ASSIGN_OR_RETURN(TensorRef b, act(p + ".conv2", oh, ow, planes));
    PANONAV_RETURN_IF_ERROR(qconv(p + ".conv2", QSource{p + ".conv2", "", p + ".bn2"}, "", a, b, 3,
                                  stride, Padding::kZero, Act::kRelu));
    PANONAV_ASSIGN_OR_RETURN(last, act(p + ".conv3", oh, ow, out_c));
    PANONAV_RETURN_IF_ERROR(qconv(p + ".conv3", QSource{p + ".conv3", "", p + ".bn3"}, "", b, last,
                                  1, 1, Padding::kZero, Act::kNone));
  } else {
    PANONAV_ASSIGN_OR_RETURN(TensorRef a, act(p + ".conv1", oh, ow, planes));
    PANONAV_RETURN_IF_ERROR(qconv(p + ".conv1", QSource{p + ".conv1", "", p + ".bn1"}, "", in, a, 3,
                                  stride, Padding::kZero, Act::kRelu));
    PANONAV_ASSIGN_OR_RETURN(last, act(p + ".conv2", oh, ow, out_c));
    PANONAV_RETURN_IF_ERROR(qconv(p + ".conv2", QSource{p + ".conv2", "", p + ".bn2"}, "", a, last,
                                  3, 1, Padding::kZero, Act::kNone));
  }
  PANONAV_ASSIGN_OR_RETURN(TensorRef out, act(p, oh, ow, out_c));
  PANONAV_RETURN_IF_ERROR(add(p + ".add", last, identity, 1.0f, true, out));
  return out;
}

// FastFC in the int8 graph:
//   out_loc = PReLU(conv_ll(loc) + conv_gl(glo)) + loc    one int8 conv over [loc|glo], an add
//   out_glo = PReLU(conv_lg(loc) + outConv(r)) + glo      two int8 convs, an add, a PReLU add
// where r = irfft2(midConv(rfft2(a))) + a, a = inConv(glo), is the float island (the spectral
// midConv and both FFTs in fp32, between a dequantise and a quantise).
Result<TensorRef> Builder::q_fourier_block(const std::string& b, TensorRef in) {
  const std::string f = b + ".block.0";
  const std::string s = f + ".conv_gg";
  const Dims di = desc(in);
  const int c = in.c;
  const int h = c / 2;
  const int m = h / 2;
  const auto hn = static_cast<std::size_t>(h);
  TensorRef loc = slice(in, 0, h);
  TensorRef glo = slice(in, h, h);
  PANONAV_ASSIGN_OR_RETURN(TensorRef out, act(f, di.h, di.w, c));

  // conv_ll + conv_gl: one int8 conv over the whole input; the two halves share the
  // per-channel weight scales (the quantiser quantises them together).
  PANONAV_ASSIGN_OR_RETURN(TensorRef lg1, act(f + ".conv_ll+gl", di.h, di.w, h));
  PANONAV_ASSIGN_OR_RETURN(std::vector<float> slopes1, w_.read(f + ".bnaf1.1.weight", hn));
  const auto n = hn * hn * 9;
  if (int8()) {
    PANONAV_ASSIGN_OR_RETURN(std::vector<std::int8_t> ll, w_.read_i8(f + ".conv_ll.qweight", n));
    PANONAV_ASSIGN_OR_RETURN(std::vector<std::int8_t> gl, w_.read_i8(f + ".conv_gl.qweight", n));
    PANONAV_ASSIGN_OR_RETURN(std::vector<float> sll, w_.read(f + ".conv_ll.wscale", hn));
    PANONAV_ASSIGN_OR_RETURN(std::vector<float> sgl, w_.read(f + ".conv_gl.wscale", hn));
    PANONAV_ASSIGN_OR_RETURN(std::vector<std::int32_t> bll, w_.read_i32(f + ".conv_ll.bias_q", hn));
    PANONAV_ASSIGN_OR_RETURN(std::vector<std::int32_t> bgl, w_.read_i32(f + ".conv_gl.bias_q", hn));
    if (sll != sgl) {
      return invalid_argument(src() + ": tensors '" + f + ".conv_ll.wscale' and '" + f +
                              ".conv_gl.wscale' differ; they run as one convolution and must be "
                              "quantised with one scale per output channel");
    }
    const std::vector<std::int8_t> wll = oihw_to_ohwi_s8(ll, h, h, 3);
    const std::vector<std::int8_t> wgl = oihw_to_ohwi_s8(gl, h, h, 3);
    std::vector<std::int8_t> weights(hn * 9 * static_cast<std::size_t>(c));
    std::vector<std::int32_t> bias(hn);
    for (std::size_t o = 0; o < hn; ++o) {
      for (std::size_t t = 0; t < 9; ++t) {
        for (std::size_t i = 0; i < hn; ++i) {
          weights[(o * 9 + t) * c + i] = wll[(o * 9 + t) * hn + i];
          weights[(o * 9 + t) * c + hn + i] = wgl[(o * 9 + t) * hn + i];
        }
      }
      const std::int64_t sum = std::int64_t{bll[o]} + bgl[o];
      if (sum > INT32_MAX || sum < INT32_MIN) {
        return invalid_argument(src() + ": '" + f + ".conv_ll.bias_q' + '" + f +
                                ".conv_gl.bias_q' overflows int32");
      }
      bias[o] = static_cast<std::int32_t>(sum);
    }
    PANONAV_RETURN_IF_ERROR(s8_layer(f + ".conv_ll+gl", in, lg1, 3, 1, Padding::kZero, Act::kPrelu,
                                     std::move(weights), sll, std::move(bias), slopes1));
  } else {
    PANONAV_ASSIGN_OR_RETURN(std::vector<float> ll, w_.read(f + ".conv_ll.weight", n));
    PANONAV_ASSIGN_OR_RETURN(std::vector<float> gl, w_.read(f + ".conv_gl.weight", n));
    PANONAV_ASSIGN_OR_RETURN(std::vector<float> bll, w_.read(f + ".conv_ll.bias", hn));
    PANONAV_ASSIGN_OR_RETURN(std::vector<float> bgl, w_.read(f + ".conv_gl.bias", hn));
    std::vector<float> wll = WeightReader::oihw_to_ohwi(ll, h, h, 3, 3);
    std::vector<float> wgl = WeightReader::oihw_to_ohwi(gl, h, h, 3, 3);
    std::vector<float> weights(hn * 9 * static_cast<std::size_t>(c));
    std::vector<float> bias(hn);
    for (std::size_t o = 0; o < hn; ++o) {
      for (std::size_t t = 0; t < 9; ++t) {
        for (std::size_t i = 0; i < hn; ++i) {
          weights[(o * 9 + t) * c + i] = wll[(o * 9 + t) * hn + i];
          weights[(o * 9 + t) * c + hn + i] = wgl[(o * 9 + t) * hn + i];
        }
      }
      bias[o] = bll[o] + bgl[o];
    }
    PANONAV_RETURN_IF_ERROR(w_.fold_batch_norm(f + ".bnaf1.0", h, weights, bias));
    const std::string input = td(in).name;
    const std::string output = td(lg1).name;
    g_.quant_convs.push_back(QuantConvInfo{f + ".conv_ll", f + ".conv_ll.bias", f + ".bnaf1.0",
                                           false, input, f + ".conv_ll+gl", output,
                                           f + ".bnaf1.1.weight"});
    g_.quant_convs.push_back(QuantConvInfo{f + ".conv_gl", f + ".conv_gl.bias", f + ".bnaf1.0",
                                           true, input, f + ".conv_ll+gl", output,
                                           f + ".bnaf1.1.weight"});
    PANONAV_RETURN_IF_ERROR(emit_conv(f + ".conv_ll+gl", in, lg1, 3, 1, Padding::kZero,
                                      std::move(weights), std::move(bias), Act::kPrelu,
                                      std::move(slopes1), {}));
  }
  PANONAV_RETURN_IF_ERROR(add(f + ".add_loc", lg1, loc, 1.0f, false, slice(out, 0, h)));

  // conv_lg, scaled by BN2 (its shift rides on outConv).
  PANONAV_ASSIGN_OR_RETURN(TensorRef lg, act(f + ".conv_lg", di.h, di.w, h));
  PANONAV_RETURN_IF_ERROR(qconv(f + ".conv_lg",
                                QSource{f + ".conv_lg", f + ".conv_lg.bias", f + ".bnaf2.0", true},
                                "", loc, lg, 3, 1, Padding::kZero, Act::kNone));

  // Spectra: inConv in int8, then the float island.
  PANONAV_ASSIGN_OR_RETURN(TensorRef a, act(s + ".a", di.h, di.w, m));
  PANONAV_RETURN_IF_ERROR(qconv(s + ".inConv",
                                QSource{s + ".inConv.0", s + ".inConv.0.bias", s + ".inConv.1"},
                                s + ".AF1.weight", glo, a, 1, 1, Padding::kZero, Act::kPrelu));
  TensorRef af = a;
  if (int8()) {
    af = new_tensor(s + ".a.f32", di.h, di.w, m);
    push_op(OpKind::kDequantize, s + ".dequantize", a, af);
  }
  const int wf2 = 2 * (di.w / 2 + 1);
  int plan = -1;
  for (std::size_t i = 0; i < g_.fft_shapes.size(); ++i) {
    if (g_.fft_shapes[i] == std::pair<int, int>(di.h, di.w)) plan = static_cast<int>(i);
  }
  if (plan < 0) {
    g_.fft_shapes.emplace_back(di.h, di.w);
    plan = static_cast<int>(g_.fft_shapes.size() - 1);
  }
  TensorRef spec = new_tensor(s + ".spectrum", di.h, wf2, m);
  push_op(OpKind::kFftForward, s + ".rfft2", af, spec, {}, plan);
  TensorRef mid = new_tensor(s + ".mid", di.h, wf2, m);
  PANONAV_RETURN_IF_ERROR(conv(s + ".midConv", s + ".midConv.0.weight", s + ".midConv.0.bias",
                               s + ".midConv.1", s + ".AF2.weight", spec, mid, 1, 1, Padding::kZero,
                               Act::kPrelu));
  TensorRef r;
  if (int8()) {
    TensorRef rf = new_tensor(s + ".irfft.f32", di.h, di.w, m);
    push_op(OpKind::kFftInverse, s + ".irfft2", mid, rf, {}, plan);
    push_op(OpKind::kAdd, s + ".add", rf, rf, af);
    PANONAV_ASSIGN_OR_RETURN(r, act(s + ".irfft", di.h, di.w, m));
    push_op(OpKind::kQuantize, s + ".quantize", rf, r);
  } else {
    PANONAV_ASSIGN_OR_RETURN(r, act(s + ".irfft", di.h, di.w, m));
    push_op(OpKind::kFftInverse, s + ".irfft2", mid, r, {}, plan);
    push_op(OpKind::kAdd, s + ".add", r, r, a);
  }

  // outConv with BN2 folded (scale and shift), then the sum, PReLU and + glo.
  PANONAV_ASSIGN_OR_RETURN(TensorRef oc, act(s + ".outConv", di.h, di.w, h));
  PANONAV_RETURN_IF_ERROR(qconv(s + ".outConv",
                                QSource{s + ".outConv", s + ".outConv.bias", f + ".bnaf2.0"}, "", r,
                                oc, 1, 1, Padding::kZero, Act::kNone));
  PANONAV_ASSIGN_OR_RETURN(TensorRef pre, act(f + ".bnaf2", di.h, di.w, h));
  PANONAV_RETURN_IF_ERROR(add(f + ".add_glo_pre", lg, oc, 1.0f, false, pre));
  PANONAV_ASSIGN_OR_RETURN(std::vector<float> slopes2, w_.read(f + ".bnaf2.1.weight", hn));
  PANONAV_RETURN_IF_ERROR(
      prelu_add(f + ".add_glo", pre, std::move(slopes2), glo, slice(out, h, h)));
  return out;
}

Status Builder::emit_conv(std::string name, TensorRef in, TensorRef out, int k, int stride,
                          Padding padding, std::vector<float> weights, std::vector<float> bias,
                          Act act, std::vector<float> slopes, const Epilogue& ep) {
  const Dims di = desc(in);
  ConvLayer layer;
  layer.shape.in_h = di.h;
  layer.shape.in_w = di.w;
  layer.shape.cin = in.c;
  layer.shape.kh = layer.shape.kw = k;
  layer.shape.stride = stride;
  layer.shape.pad = k / 2;
  layer.shape.padding = padding;
  layer.shape.out_h = (di.h + 2 * layer.shape.pad - k) / stride + 1;
  layer.shape.out_w = (di.w + 2 * layer.shape.pad - k) / stride + 1;
  layer.shape.cout = out.c;
  const Dims dout = desc(out);
  if (dout.h != layer.shape.out_h || dout.w != layer.shape.out_w) {
    return internal_error(name + ": output tensor is " + std::to_string(dout.h) + "x" +
                          std::to_string(dout.w) + ", the convolution gives " +
                          std::to_string(layer.shape.out_h) + "x" +
                          std::to_string(layer.shape.out_w));
  }
  layer.activation = act == Act::kNone   ? Activation::kNone
                     : act == Act::kRelu ? Activation::kRelu
                                         : Activation::kPrelu;
  layer.residual_mode = ep.residual.valid() ? ep.mode : ResidualMode::kNone;
  layer.weights = std::move(weights);
  layer.bias = std::move(bias);
  layer.slopes = std::move(slopes);

  Op op;
  op.kind = OpKind::kConv;
  op.name = std::move(name);
  op.in = in;
  op.out = out;
  op.residual = ep.residual;
  op.residual_scale = ep.residual_scale;
  op.accumulate = ep.accumulate;
  op.conv = static_cast<int>(g_.convs.size());
  op.macs = static_cast<std::uint64_t>(layer.shape.out_h) * layer.shape.out_w * layer.shape.cout *
            layer.shape.cin * k * k;
  g_.convs.push_back(std::move(layer));
  g_.ops.push_back(std::move(op));
  return Status::ok();
}

Status Builder::conv(const std::string& name, const std::string& wname, const std::string& bname,
                     const std::string& bn, const std::string& prelu, TensorRef in, TensorRef out,
                     int k, int stride, Padding padding, Act act, const Epilogue& ep) {
  const auto n = static_cast<std::size_t>(out.c) * in.c * k * k;
  PANONAV_ASSIGN_OR_RETURN(std::vector<float> oihw, w_.read(wname, n));
  std::vector<float> weights = WeightReader::oihw_to_ohwi(oihw, out.c, in.c, k, k);
  std::vector<float> bias;
  if (!bname.empty()) {
    PANONAV_ASSIGN_OR_RETURN(bias, w_.read(bname, static_cast<std::size_t>(out.c)));
  }
  if (!bn.empty()) PANONAV_RETURN_IF_ERROR(w_.fold_batch_norm(bn, out.c, weights, bias));
  std::vector<float> slopes;
  if (act == Act::kPrelu) {
    PANONAV_ASSIGN_OR_RETURN(slopes, w_.read(prelu, static_cast<std::size_t>(out.c)));
  }
  return emit_conv(name, in, out, k, stride, padding, std::move(weights), std::move(bias), act,
                   std::move(slopes), ep);
}

Result<TensorRef> Builder::circ_conv(const std::string& p, TensorRef in, int out_c, int k, bool bn,
                                     Act act, const Epilogue& ep, TensorRef out) {
  const Dims di = desc(in);
  if (!out.valid()) out = new_tensor(p, di.h, di.w, out_c);
  PANONAV_RETURN_IF_ERROR(conv(p, p + ".Conv.weight", p + ".Conv.bias", bn ? p + ".bn" : "",
                               p + ".prelu.weight", in, out, k, 1, Padding::kCircular, act, ep));
  return out;
}

Result<TensorRef> Builder::wconv(const std::string& p, TensorRef in, int out_c, Act act,
                                 const Epilogue& ep, TensorRef out) {
  const int q = in.c / 4;
  PANONAV_ASSIGN_OR_RETURN(TensorRef a, circ_conv(p + ".layer1.0", in, q, 1, true, act));
  PANONAV_ASSIGN_OR_RETURN(TensorRef b, circ_conv(p + ".layer1.2", a, q, 3, true, act));
  return circ_conv(p + ".layer1.4", b, out_c, 1, true, act, ep, out);
}

// Spectra(h) on `glo`, accumulated (through outConv) onto `out`, which already holds the
// BN-scaled conv_lg(loc); `out` then gets PReLU(AF2 of FastFC) and the + glo residual.
Status Builder::spectra(const std::string& f, TensorRef glo, TensorRef out) {
  const std::string s = f + ".conv_gg";
  const Dims dg = desc(glo);
  const int h = glo.c;
  const int m = h / 2;
  TensorRef a = new_tensor(s + ".a", dg.h, dg.w, m);
  PANONAV_RETURN_IF_ERROR(conv(s + ".inConv", s + ".inConv.0.weight", s + ".inConv.0.bias",
                               s + ".inConv.1", s + ".AF1.weight", glo, a, 1, 1, Padding::kZero,
                               Act::kPrelu));
  const int wf2 = 2 * (dg.w / 2 + 1);
  int plan = -1;
  for (std::size_t i = 0; i < g_.fft_shapes.size(); ++i) {
    if (g_.fft_shapes[i] == std::pair<int, int>(dg.h, dg.w)) plan = static_cast<int>(i);
  }
  if (plan < 0) {
    g_.fft_shapes.emplace_back(dg.h, dg.w);
    plan = static_cast<int>(g_.fft_shapes.size() - 1);
  }
  TensorRef spec = new_tensor(s + ".spectrum", dg.h, wf2, m);
  push_op(OpKind::kFftForward, s + ".rfft2", a, spec, {}, plan);

  TensorRef mid = new_tensor(s + ".mid", dg.h, wf2, m);
  PANONAV_RETURN_IF_ERROR(conv(s + ".midConv", s + ".midConv.0.weight", s + ".midConv.0.bias",
                               s + ".midConv.1", s + ".AF2.weight", spec, mid, 1, 1, Padding::kZero,
                               Act::kPrelu));
  TensorRef r = new_tensor(s + ".irfft", dg.h, dg.w, m);
  push_op(OpKind::kFftInverse, s + ".irfft2", mid, r, {}, plan);

  push_op(OpKind::kAdd, s + ".add", r, r, a);

  // outConv, scaled by FastFC's bnaf2, accumulated onto conv_lg's result.
  const auto n = static_cast<std::size_t>(h) * m;
  PANONAV_ASSIGN_OR_RETURN(std::vector<float> wout, w_.read(s + ".outConv.weight", n));
  PANONAV_ASSIGN_OR_RETURN(std::vector<float> bout,
                           w_.read(s + ".outConv.bias", static_cast<std::size_t>(h)));
  // fold_batch_norm gives b' = (b_out - mean) k + beta; conv_lg carries only b_lg k, so this
  // accumulating conv carries the BN shift.
  std::vector<float> wscaled = std::move(wout);
  std::vector<float> bscaled = std::move(bout);
  PANONAV_RETURN_IF_ERROR(w_.fold_batch_norm(f + ".bnaf2.0", h, wscaled, bscaled));
  PANONAV_ASSIGN_OR_RETURN(std::vector<float> slopes,
                           w_.read(f + ".bnaf2.1.weight", static_cast<std::size_t>(h)));
  Epilogue ep;
  ep.accumulate = true;
  ep.residual = glo;
  ep.mode = ResidualMode::kAfterActivation;
  return emit_conv(s + ".outConv", r, out, 1, 1, Padding::kZero, std::move(wscaled),
                   std::move(bscaled), Act::kPrelu, std::move(slopes), ep);
}

Result<TensorRef> Builder::fourier_block(const std::string& b, TensorRef in) {
  const std::string f = b + ".block.0";
  const Dims di = desc(in);
  const int c = in.c;
  const int h = c / 2;
  TensorRef loc = slice(in, 0, h);
  TensorRef glo = slice(in, h, h);
  TensorRef out = new_tensor(f, di.h, di.w, c);
  const auto n = static_cast<std::size_t>(h) * h * 9;

  // out_loc = PReLU(BN1(conv_ll(loc) + conv_gl(glo))) + loc, as one conv over [loc | glo].
  {
    PANONAV_ASSIGN_OR_RETURN(std::vector<float> ll, w_.read(f + ".conv_ll.weight", n));
    PANONAV_ASSIGN_OR_RETURN(std::vector<float> gl, w_.read(f + ".conv_gl.weight", n));
    PANONAV_ASSIGN_OR_RETURN(std::vector<float> bll,
                             w_.read(f + ".conv_ll.bias", static_cast<std::size_t>(h)));
    PANONAV_ASSIGN_OR_RETURN(std::vector<float> bgl,
                             w_.read(f + ".conv_gl.bias", static_cast<std::size_t>(h)));
    std::vector<float> wll = WeightReader::oihw_to_ohwi(ll, h, h, 3, 3);
    std::vector<float> wgl = WeightReader::oihw_to_ohwi(gl, h, h, 3, 3);
    std::vector<float> weights(static_cast<std::size_t>(h) * 9 * c);
    std::vector<float> bias(static_cast<std::size_t>(h));
    for (std::size_t o = 0; o < static_cast<std::size_t>(h); ++o) {
      for (std::size_t t = 0; t < 9; ++t) {
        for (std::size_t i = 0; i < static_cast<std::size_t>(h); ++i) {
          weights[(o * 9 + t) * c + i] = wll[(o * 9 + t) * h + i];
          weights[(o * 9 + t) * c + h + i] = wgl[(o * 9 + t) * h + i];
        }
      }
      bias[o] = bll[o] + bgl[o];
    }
    PANONAV_RETURN_IF_ERROR(w_.fold_batch_norm(f + ".bnaf1.0", h, weights, bias));
    PANONAV_ASSIGN_OR_RETURN(std::vector<float> slopes,
                             w_.read(f + ".bnaf1.1.weight", static_cast<std::size_t>(h)));
    Epilogue ep;
    ep.residual = loc;
    ep.mode = ResidualMode::kAfterActivation;
    PANONAV_RETURN_IF_ERROR(emit_conv(f + ".conv_ll+gl", in, slice(out, 0, h), 3, 1, Padding::kZero,
                                      std::move(weights), std::move(bias), Act::kPrelu,
                                      std::move(slopes), ep));
  }
  // out_glo = PReLU(BN2(conv_gg(glo) + conv_lg(loc))) + glo.
  {
    PANONAV_ASSIGN_OR_RETURN(std::vector<float> lg, w_.read(f + ".conv_lg.weight", n));
    PANONAV_ASSIGN_OR_RETURN(std::vector<float> blg,
                             w_.read(f + ".conv_lg.bias", static_cast<std::size_t>(h)));
    std::vector<float> weights = WeightReader::oihw_to_ohwi(lg, h, h, 3, 3);
    // Scale only: the BN shift is carried by the accumulating outConv in spectra().
    std::vector<double> scale, shift;
    PANONAV_RETURN_IF_ERROR(w_.batch_norm_affine(f + ".bnaf2.0", h, scale, shift));
    std::vector<float> bias = std::move(blg);
    WeightReader::scale_conv(scale, nullptr, weights, bias);
    PANONAV_RETURN_IF_ERROR(emit_conv(f + ".conv_lg", loc, slice(out, h, h), 3, 1, Padding::kZero,
                                      std::move(weights), std::move(bias), Act::kNone, {}, {}));
  }
  PANONAV_RETURN_IF_ERROR(spectra(f, glo, slice(out, h, h)));
  return out;
}

TensorRef Builder::resize(const std::string& name, TensorRef in, TensorRef out,
                          kernels::ResizeMode mode, float scale_factor, bool accumulate,
                          float input_scale, TensorRef residual, float residual_scale) {
  Op op;
  op.kind = OpKind::kResize;
  op.name = name;
  op.in = in;
  op.out = out;
  op.residual = residual;
  op.residual_scale = residual_scale;
  op.accumulate = accumulate;
  op.resize.mode = mode;
  op.resize.scale_factor = scale_factor;
  op.resize.accumulate = accumulate;
  op.resize.input_scale = input_scale;
  op.resize.residual_scale = residual_scale;
  g_.ops.push_back(op);
  return out;
}

TensorRef Builder::down(const std::string& name, TensorRef in) {
  const Dims d = desc(in);
  TensorRef out = new_tensor(name, d.h / 2, d.w / 2, in.c);
  return resize(name, in, out, kernels::ResizeMode::kHalfPixel, 0.5f, false, 1.0f);
}

Result<TensorRef> Builder::resnet_block(const std::string& p, TensorRef in, int planes,
                                        int stride) {
  const Dims di = desc(in);
  const bool bottleneck = cfg_.backbone == Backbone::kResNet50;
  const int out_c = planes * cfg_.expansion();
  const int oh = (di.h + 2 - 3) / stride + 1;
  const int ow = (di.w + 2 - 3) / stride + 1;
  TensorRef identity = in;
  if (stride != 1 || in.c != out_c) {
    identity = new_tensor(p + ".downsample", oh, ow, out_c);
    PANONAV_RETURN_IF_ERROR(conv(p + ".downsample", p + ".downsample.0.weight", "",
                                 p + ".downsample.1", "", in, identity, 1, stride, Padding::kZero,
                                 Act::kNone));
  }
  Epilogue ep;
  ep.residual = identity;
  ep.mode = ResidualMode::kBeforeActivation;
  TensorRef out = new_tensor(p, oh, ow, out_c);
  if (bottleneck) {
    TensorRef a = new_tensor(p + ".conv1", di.h, di.w, planes);
    PANONAV_RETURN_IF_ERROR(conv(p + ".conv1", p + ".conv1.weight", "", p + ".bn1", "", in, a, 1, 1,
                                 Padding::kZero, Act::kRelu));
    TensorRef b = new_tensor(p + ".conv2", oh, ow, planes);
    PANONAV_RETURN_IF_ERROR(conv(p + ".conv2", p + ".conv2.weight", "", p + ".bn2", "", a, b, 3,
                                 stride, Padding::kZero, Act::kRelu));
    PANONAV_RETURN_IF_ERROR(conv(p + ".conv3", p + ".conv3.weight", "", p + ".bn3", "", b, out, 1,
                                 1, Padding::kZero, Act::kRelu, ep));
  } else {
    TensorRef a = new_tensor(p + ".conv1", oh, ow, planes);
    PANONAV_RETURN_IF_ERROR(conv(p + ".conv1", p + ".conv1.weight", "", p + ".bn1", "", in, a, 3,
                                 stride, Padding::kZero, Act::kRelu));
    PANONAV_RETURN_IF_ERROR(conv(p + ".conv2", p + ".conv2.weight", "", p + ".bn2", "", a, out, 3,
                                 1, Padding::kZero, Act::kRelu, ep));
  }
  return out;
}

Result<std::array<TensorRef, 4>> Builder::backbone(TensorRef x) {
  const std::string p = "feature_extractor.encoder.";
  const Dims dx = desc(x);
  TensorRef stem, pooled;
  if (decomposed()) {
    PANONAV_ASSIGN_OR_RETURN(stem, act(p + "conv1", dx.h / 2, dx.w / 2, cfg_.stem_width));
    PANONAV_RETURN_IF_ERROR(qconv(p + "conv1", QSource{p + "conv1", "", p + "bn1"}, "", x, stem, 7,
                                  2, Padding::kZero, Act::kRelu));
    // Monotone: int8 max pooling keeps its input's parameters (no entry in the file).
    pooled = new_tensor(p + "maxpool", dx.h / 4, dx.w / 4, cfg_.stem_width, td(stem).type);
    g_.tensors.back().scale = td(stem).scale;
    g_.tensors.back().zero_point = td(stem).zero_point;
    g_.tensors.back().params_of = td(stem).name;
  } else {
    stem = new_tensor(p + "conv1", dx.h / 2, dx.w / 2, cfg_.stem_width);
    PANONAV_RETURN_IF_ERROR(conv(p + "conv1", p + "conv1.weight", "", p + "bn1", "", x, stem, 7, 2,
                                 Padding::kZero, Act::kRelu));
    pooled = new_tensor(p + "maxpool", dx.h / 4, dx.w / 4, cfg_.stem_width);
  }
  push_op(OpKind::kMaxPool, p + "maxpool", stem, pooled);

  static constexpr int kBlocks18[4] = {2, 2, 2, 2};
  static constexpr int kBlocks34[4] = {3, 4, 6, 3};
  const int* blocks = cfg_.backbone == Backbone::kResNet18 ? kBlocks18 : kBlocks34;
  std::array<TensorRef, 4> features;
  TensorRef t = pooled;
  for (int s = 0; s < 4; ++s) {
    for (int b = 0; b < blocks[s]; ++b) {
      const std::string name = p + "layer" + std::to_string(s + 1) + "." + std::to_string(b);
      const int stride = (s > 0 && b == 0) ? 2 : 1;
      const int planes = cfg_.stage_planes[static_cast<std::size_t>(s)];
      if (decomposed()) {
        PANONAV_ASSIGN_OR_RETURN(t, q_resnet_block(name, t, planes, stride));
      } else {
        PANONAV_ASSIGN_OR_RETURN(t, resnet_block(name, t, planes, stride));
      }
    }
    features[static_cast<std::size_t>(s)] = t;
  }
  return features;
}

Result<Graph> Builder::build() {
  if (decomposed()) return build_decomposed();
  const int H = cfg_.input_h;
  const int W = cfg_.input_w;
  TensorRef x = new_tensor("input", H, W, 3);
  push_op(OpKind::kNormalize, "normalize", {}, x);

  PANONAV_ASSIGN_OR_RETURN(auto feats, backbone(x));
  Epilogue add1;
  add1.mode = ResidualMode::kAfterActivation;

  // Encoder.
  std::array<TensorRef, 4> f;
  PANONAV_ASSIGN_OR_RETURN(f[0], fourier_block("Encoder.FB1", feats[0]));
  for (int i = 1; i < 4; ++i) {
    const std::string n = std::to_string(i);
    TensorRef dn = down("Encoder.down" + n, f[static_cast<std::size_t>(i - 1)]);
    Epilogue ep = add1;
    ep.residual = feats[static_cast<std::size_t>(i)];
    PANONAV_ASSIGN_OR_RETURN(
        TensorRef t, wconv("Encoder.convB" + n, dn, cfg_.feature_width(i), Act::kPrelu, ep));
    PANONAV_ASSIGN_OR_RETURN(f[static_cast<std::size_t>(i)],
                             fourier_block("Encoder.FB" + std::to_string(i + 1), t));
  }
  PANONAV_ASSIGN_OR_RETURN(TensorRef z, wconv("Encoder.convB4", f[3], cfg_.latent, Act::kPrelu));

  // Decoder: d1 at 1/32, then conv, upsample, add alpha * skip, FourierBlock.
  std::array<TensorRef, 6> d;
  {
    PANONAV_ASSIGN_OR_RETURN(float a4, w_.read_scalar("Decoder.alpha4"));
    Epilogue ep = add1;
    ep.residual = f[3];
    ep.residual_scale = a4;
    PANONAV_ASSIGN_OR_RETURN(TensorRef t,
                             wconv("Decoder.convB4", z, cfg_.feature_width(3), Act::kPrelu, ep));
    PANONAV_ASSIGN_OR_RETURN(d[0], fourier_block("Decoder.FB4", t));
  }
  for (int k = 3; k >= 1; --k) {
    const std::string n = std::to_string(k);
    const TensorRef skip = f[static_cast<std::size_t>(k - 1)];
    PANONAV_ASSIGN_OR_RETURN(float alpha, w_.read_scalar("Decoder.alpha" + n));
    PANONAV_ASSIGN_OR_RETURN(TensorRef u,
                             wconv("Decoder.convB" + n, d[static_cast<std::size_t>(3 - k)],
                                   cfg_.feature_width(k - 1), Act::kPrelu));
    const Dims ds = desc(skip);
    TensorRef t = new_tensor("Decoder.up" + n, ds.h, ds.w, skip.c);
    resize("Decoder.up" + n, u, t, kernels::ResizeMode::kHalfPixel, 2.0f, false, 1.0f, skip, alpha);
    PANONAV_ASSIGN_OR_RETURN(d[static_cast<std::size_t>(4 - k)],
                             fourier_block("Decoder.FB" + n, t));
  }
  for (int u = 1; u <= 2; ++u) {
    const std::string p = "Decoder.U" + std::to_string(u);
    PANONAV_ASSIGN_OR_RETURN(
        TensorRef c, wconv(p + ".0", d[static_cast<std::size_t>(2 + u)],
                           cfg_.decoder_tail[static_cast<std::size_t>(u - 1)], Act::kPrelu));
    const Dims dc = desc(c);
    TensorRef up = new_tensor(p + ".up", dc.h * 2, dc.w * 2, c.c);
    resize(p + ".up", c, up, kernels::ResizeMode::kHalfPixel, 2.0f, false, 1.0f);
    PANONAV_ASSIGN_OR_RETURN(d[static_cast<std::size_t>(3 + u)], fourier_block(p + ".2", up));
  }

  // Heads: mediators to head_width, upsampled (align_corners) to full size and summed.
  auto head = [&](const std::string& p, std::span<const TensorRef> inputs,
                  Act act) -> Result<TensorRef> {
    TensorRef sum = new_tensor(p + ".sum", H, W, cfg_.head_width);
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      const std::string n = std::to_string(i);
      float alpha = 1.0f;
      if (i > 0) {
        PANONAV_ASSIGN_OR_RETURN(alpha, w_.read_scalar(p + ".alphas." + n));
      }
      PANONAV_ASSIGN_OR_RETURN(
          TensorRef m, wconv(p + ".ScaleMediator." + n + ".0", inputs[i], cfg_.head_width, act));
      resize(p + ".ScaleMediator." + n + ".1", m, sum, kernels::ResizeMode::kAlignCorners, 0.0f,
             i > 0, alpha);
    }
    return sum;
  };
  const std::array<TensorRef, 5> sem_in = {d[1], d[2], d[3], d[4], d[5]};
  PANONAV_ASSIGN_OR_RETURN(TensorRef ssum, head("SemanticSegmentator", sem_in, Act::kRelu));
  PANONAV_ASSIGN_OR_RETURN(TensorRef logits, circ_conv("SemanticSegmentator.outSemanticConv", ssum,
                                                       cfg_.num_classes, 3, true, Act::kRelu));
  const std::array<TensorRef, 3> dep_in = {d[3], d[4], d[5]};
  PANONAV_ASSIGN_OR_RETURN(TensorRef dsum, head("DepthEstimator", dep_in, Act::kPrelu));
  PANONAV_ASSIGN_OR_RETURN(TensorRef depth,
                           circ_conv("DepthEstimator.outDepthConv", dsum, 1, 3, false, Act::kRelu));
  TensorRef labels = new_tensor("labels", H, W, 1, DataType::kU8);
  push_op(OpKind::kArgmax, "argmax", logits, labels);

  g_.depth = depth.tensor;
  g_.logits = logits.tensor;
  g_.labels = labels.tensor;
  for (int t : {g_.depth, g_.logits, g_.labels}) {
    g_.tensors[static_cast<std::size_t>(t)].keep_to_end = true;
  }
  return std::move(g_);
}

// The depth head with "depth_head": "float": int8 mediators, each dequantised at its own low
// resolution, then the resize-sum and outDepthConv in fp32. outDepthConv's int8-stored weights
// are used as real values (qweight * wscale; bias_q at the scale s_sum * wscale, s_sum from
// the file's DepthEstimator.sum entry), so the file layout does not change; only the sum and
// the depth stay fp32.
Result<TensorRef> Builder::float_depth_head(std::span<const TensorRef> inputs) {
  const std::string p = "DepthEstimator";
  const int H = cfg_.input_h, W = cfg_.input_w;
  Op op;
  op.kind = OpKind::kResizeSum;
  op.name = p + ".sum";
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const std::string n = std::to_string(i);
    float alpha = 1.0f;
    if (i > 0) {
      PANONAV_ASSIGN_OR_RETURN(alpha, w_.read_scalar(p + ".alphas." + n));
    }
    PANONAV_ASSIGN_OR_RETURN(TensorRef m, q_wconv(p + ".ScaleMediator." + n + ".0", inputs[i],
                                                  cfg_.head_width, Act::kPrelu));
    const Dims dm = desc(m);
    const std::string mname = td(m).name;
    TensorRef mf = new_tensor(mname + ".f32", dm.h, dm.w, m.c);
    push_op(OpKind::kDequantize, mname + ".dequantize", m, mf);
    op.inputs.push_back(mf);
    op.alphas.push_back(alpha);
  }
  TensorRef sum = new_tensor(p + ".sum", H, W, cfg_.head_width);
  op.out = sum;
  g_.ops.push_back(std::move(op));
  const std::string c = p + ".outDepthConv";
  float_keys_.push_back(p + ".sum");
  float_keys_.push_back(c);
  float s_sum = 1.0f;
  if (w_.has_weights()) {
    const ActivationQuant* a = cfg_.quantisation.find(p + ".sum");
    if (a == nullptr) {
      return not_found(src() + ": quantisation.activations has no entry for tensor '" + p +
                       ".sum' (the scale of outDepthConv's bias)");
    }
    s_sum = a->scale;
  }
  const auto n = static_cast<std::size_t>(cfg_.head_width) * 9;
  PANONAV_ASSIGN_OR_RETURN(std::vector<std::int8_t> q, w_.read_i8(c + ".Conv.qweight", n));
  PANONAV_ASSIGN_OR_RETURN(std::vector<float> ws, w_.read(c + ".Conv.wscale", 1));
  PANONAV_ASSIGN_OR_RETURN(std::vector<std::int32_t> bq, w_.read_i32(c + ".Conv.bias_q", 1));
  std::vector<float> oihw(n);
  for (std::size_t i = 0; i < n; ++i) oihw[i] = static_cast<float>(q[i]) * ws[0];
  std::vector<float> bias = {
      static_cast<float>(static_cast<double>(bq[0]) * double(s_sum) * double(ws[0]))};
  TensorRef depth = new_tensor("depth", H, W, 1);
  PANONAV_RETURN_IF_ERROR(emit_conv(c, sum, depth, 3, 1, Padding::kCircular,
                                    WeightReader::oihw_to_ohwi(oihw, 1, cfg_.head_width, 3, 3),
                                    std::move(bias), Act::kRelu, {}, {}));
  return depth;
}

Result<Graph> Builder::build_decomposed() {
  const int H = cfg_.input_h;
  const int W = cfg_.input_w;
  PANONAV_ASSIGN_OR_RETURN(TensorRef x, act("input", H, W, 3));
  push_op(OpKind::kNormalize, "normalize", {}, x);
  PANONAV_ASSIGN_OR_RETURN(auto feats, backbone(x));

  std::array<TensorRef, 4> f;
  PANONAV_ASSIGN_OR_RETURN(f[0], q_fourier_block("Encoder.FB1", feats[0]));
  for (int i = 1; i < 4; ++i) {
    const std::string n = std::to_string(i);
    const TensorRef prev = f[static_cast<std::size_t>(i - 1)];
    const Dims dp = desc(prev);
    PANONAV_ASSIGN_OR_RETURN(TensorRef dn, act("Encoder.down" + n, dp.h / 2, dp.w / 2, prev.c));
    PANONAV_RETURN_IF_ERROR(
        q_resize("Encoder.down" + n, prev, dn, kernels::ResizeMode::kHalfPixel, 0.5f));
    PANONAV_ASSIGN_OR_RETURN(TensorRef t, q_wconv("Encoder.convB" + n, dn, cfg_.feature_width(i),
                                                  Act::kPrelu, feats[static_cast<std::size_t>(i)]));
    PANONAV_ASSIGN_OR_RETURN(f[static_cast<std::size_t>(i)],
                             q_fourier_block("Encoder.FB" + std::to_string(i + 1), t));
  }
  PANONAV_ASSIGN_OR_RETURN(TensorRef z, q_wconv("Encoder.convB4", f[3], cfg_.latent, Act::kPrelu));

  std::array<TensorRef, 6> d;
  {
    PANONAV_ASSIGN_OR_RETURN(float a4, w_.read_scalar("Decoder.alpha4"));
    PANONAV_ASSIGN_OR_RETURN(
        TensorRef t, q_wconv("Decoder.convB4", z, cfg_.feature_width(3), Act::kPrelu, f[3], a4));
    PANONAV_ASSIGN_OR_RETURN(d[0], q_fourier_block("Decoder.FB4", t));
  }
  for (int k = 3; k >= 1; --k) {
    const std::string n = std::to_string(k);
    const TensorRef skip = f[static_cast<std::size_t>(k - 1)];
    PANONAV_ASSIGN_OR_RETURN(float alpha, w_.read_scalar("Decoder.alpha" + n));
    PANONAV_ASSIGN_OR_RETURN(TensorRef u,
                             q_wconv("Decoder.convB" + n, d[static_cast<std::size_t>(3 - k)],
                                     cfg_.feature_width(k - 1), Act::kPrelu));
    const Dims ds = desc(skip);
    PANONAV_ASSIGN_OR_RETURN(TensorRef up, act("Decoder.up" + n + ".resize", ds.h, ds.w, skip.c));
    PANONAV_RETURN_IF_ERROR(
        q_resize("Decoder.up" + n + ".resize", u, up, kernels::ResizeMode::kHalfPixel, 2.0f));
    PANONAV_ASSIGN_OR_RETURN(TensorRef t, act("Decoder.up" + n, ds.h, ds.w, skip.c));
    PANONAV_RETURN_IF_ERROR(add("Decoder.up" + n, up, skip, alpha, false, t));
    PANONAV_ASSIGN_OR_RETURN(d[static_cast<std::size_t>(4 - k)],
                             q_fourier_block("Decoder.FB" + n, t));
  }
  for (int u = 1; u <= 2; ++u) {
    const std::string p = "Decoder.U" + std::to_string(u);
    PANONAV_ASSIGN_OR_RETURN(
        TensorRef c, q_wconv(p + ".0", d[static_cast<std::size_t>(2 + u)],
                             cfg_.decoder_tail[static_cast<std::size_t>(u - 1)], Act::kPrelu));
    const Dims dc = desc(c);
    PANONAV_ASSIGN_OR_RETURN(TensorRef up, act(p + ".up", dc.h * 2, dc.w * 2, c.c));
    PANONAV_RETURN_IF_ERROR(q_resize(p + ".up", c, up, kernels::ResizeMode::kHalfPixel, 2.0f));
    PANONAV_ASSIGN_OR_RETURN(d[static_cast<std::size_t>(3 + u)], q_fourier_block(p + ".2", up));
  }

  // Heads: the mediators (int8), then one fused resize-and-sum into P.sum, requantised once
  // (as the fp32 graph accumulates its resizes): sum = up(m_0) + sum_i alpha_i * up(m_i).
  auto head = [&](const std::string& p, std::span<const TensorRef> inputs,
                  Act a) -> Result<TensorRef> {
    Op op;
    op.kind = OpKind::kResizeSum;
    op.name = p + ".sum";
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      const std::string n = std::to_string(i);
      float alpha = 1.0f;
      if (i > 0) {
        PANONAV_ASSIGN_OR_RETURN(alpha, w_.read_scalar(p + ".alphas." + n));
      }
      PANONAV_ASSIGN_OR_RETURN(
          TensorRef m, q_wconv(p + ".ScaleMediator." + n + ".0", inputs[i], cfg_.head_width, a));
      op.inputs.push_back(m);
      op.alphas.push_back(alpha);
    }
    PANONAV_ASSIGN_OR_RETURN(TensorRef sum, act(p + ".sum", H, W, cfg_.head_width));
    op.out = sum;
    op.s8rsum.mode = kernels::ResizeMode::kAlignCorners;
    if (int8() && w_.has_weights()) {
      std::vector<float> scales;
      std::vector<std::int32_t> zps;
      for (TensorRef m : op.inputs) {
        scales.push_back(td(m).scale);
        zps.push_back(td(m).zero_point);
      }
      const Status st = kernels::s8_resize_sum_params(
          kernels::ResizeMode::kAlignCorners, 0.0f, static_cast<int>(op.inputs.size()),
          scales.data(), zps.data(), op.alphas.data(), td(sum).scale, td(sum).zero_point,
          &op.s8rsum);
      if (!st.is_ok()) {
        return invalid_argument(src() + ": resize sum into tensor '" + p +
                                ".sum': " + st.message());
      }
    }
    g_.ops.push_back(std::move(op));
    return sum;
  };
  const std::array<TensorRef, 5> sem_in = {d[1], d[2], d[3], d[4], d[5]};
  PANONAV_ASSIGN_OR_RETURN(TensorRef ssum, head("SemanticSegmentator", sem_in, Act::kRelu));
  PANONAV_ASSIGN_OR_RETURN(
      TensorRef qlogits, q_circ_conv("SemanticSegmentator.outSemanticConv", ssum, cfg_.num_classes,
                                     3, true, Act::kRelu));
  const std::array<TensorRef, 3> dep_in = {d[3], d[4], d[5]};
  const bool float_depth = int8() && cfg_.quantisation.depth_head == "float";
  TensorRef qdepth;
  if (float_depth) {
    PANONAV_ASSIGN_OR_RETURN(qdepth, float_depth_head(dep_in));
  } else {
    PANONAV_ASSIGN_OR_RETURN(TensorRef dsum, head("DepthEstimator", dep_in, Act::kPrelu));
    PANONAV_ASSIGN_OR_RETURN(
        qdepth, q_circ_conv("DepthEstimator.outDepthConv", dsum, 1, 3, false, Act::kRelu));
  }
  TensorRef labels = new_tensor("labels", H, W, 1, DataType::kU8);
  push_op(OpKind::kArgmax, "argmax", qlogits, labels);
  TensorRef logits = qlogits, depth = qdepth;
  if (int8()) {
    // The API's outputs are fp32: dequantised once, after the argmax on the int8 logits.
    logits = new_tensor("logits", H, W, cfg_.num_classes);
    push_op(OpKind::kDequantize, "logits.dequantize", qlogits, logits);
    if (float_depth) {
      depth = qdepth;  // already fp32
    } else {
      depth = new_tensor("depth", H, W, 1);
      push_op(OpKind::kDequantize, "depth.dequantize", qdepth, depth);
    }
  }
  PANONAV_RETURN_IF_ERROR(check_activation_names());
  g_.depth = depth.tensor;
  g_.logits = logits.tensor;
  g_.labels = labels.tensor;
  for (int t : {g_.depth, g_.logits, g_.labels}) {
    g_.tensors[static_cast<std::size_t>(t)].keep_to_end = true;
  }
  return std::move(g_);
}

}  // namespace

Result<Graph> build_fredsnet(const FredsnetConfig& config, const Model* model, GraphMode mode) {
  if (config.is_int8()) {
    if (config.quantisation.spectral != "float") {
      return unsupported("quantisation.spectral \"" + config.quantisation.spectral +
                         "\": this engine runs FastFC's spectral path as a float island only "
                         "(\"float\")");
    }
    mode = GraphMode::kInt8;
  } else if (mode == GraphMode::kInt8) {
    return invalid_argument("an int8 graph needs an int8 model (precision \"int8\")");
  }
  Builder b(config, model, mode);
  return b.build();
}

}  // namespace panonav::nn
