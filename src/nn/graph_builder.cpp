// SPDX-License-Identifier: Apache-2.0
#include "nn/graph_builder.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <utility>

#include "kernels/s8_pointwise.hpp"
#include "kernels/s8_requant.hpp"

namespace panonav::nn {

using kernels::Activation;
using kernels::Padding;

namespace {

Activation activation(Act act) {
  return act == Act::kNone   ? Activation::kNone
         : act == Act::kRelu ? Activation::kRelu
                             : Activation::kPrelu;
}

std::uint64_t conv_macs(const kernels::Conv2dShape& s) {
  return static_cast<std::uint64_t>(s.out_h) * s.out_w * s.cout * s.cin * s.kh * s.kw;
}

}  // namespace

TensorRef GraphBuilder::new_tensor(std::string name, int h, int w, int c, DataType type) {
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

Result<TensorRef> GraphBuilder::act(const std::string& name, int h, int w, int c) {
  for (const TensorDesc& d : g_.tensors) {
    if (d.name == name) return internal_error("int8 graph: two tensors named '" + name + "'");
  }
  TensorRef r = new_tensor(name, h, w, c, int8() ? DataType::kS8 : DataType::kF32);
  TensorDesc& d = g_.tensors.back();
  d.quantised = true;
  if (quantised_weights()) {
    const ActivationQuant* a = cfg_.quantisation.find(name);
    if (a == nullptr) {
      return not_found(src() + ": quantisation.activations has no entry for tensor '" + name + "'");
    }
    d.scale = a->scale;
    d.zero_point = a->zero_point;
  }
  return r;
}

Status GraphBuilder::check_activation_names() const {
  if (!quantised_weights()) return Status::ok();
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

Op GraphBuilder::make_op(OpKind kind, std::string name, TensorRef in, TensorRef out,
                         TensorRef in2) {
  Op op;
  op.kind = kind;
  op.name = std::move(name);
  op.in = in;
  op.in2 = in2;
  op.out = out;
  return op;
}

void GraphBuilder::push_op(OpKind kind, std::string name, TensorRef in, TensorRef out,
                           TensorRef in2, int fft_plan) {
  Op op = make_op(kind, std::move(name), in, out, in2);
  if (kind == OpKind::kFftForward || kind == OpKind::kFftInverse) {
    op.params = FftOpParams{fft_plan, -1, 0};
  } else if (kind == OpKind::kAdd) {
    op.params = AddOpParams{};  // a plain sum
  }
  g_.ops.push_back(std::move(op));
}

TensorRef GraphBuilder::max_pool(const std::string& name, TensorRef in) {
  const TensorDesc src_desc = td(in);  // a copy: new_tensor() may move the descriptors
  // Halved, as the configuration's input sizes (multiples of 32) make every level exact.
  TensorRef out = new_tensor(name, src_desc.h / 2, src_desc.w / 2, in.c, src_desc.type);
  if (src_desc.quantised) {
    // Monotone: int8 max pooling keeps its input's parameters (no entry in the file,
    // docs/QUANTISATION.md).
    TensorDesc& d = g_.tensors.back();
    d.scale = src_desc.scale;
    d.zero_point = src_desc.zero_point;
    d.params_of = src_desc.name;
  }
  push_op(OpKind::kMaxPool, name, in, out);
  return out;
}

int GraphBuilder::fft_plan(int h, int w) {
  int plan = -1;
  for (std::size_t i = 0; i < g_.fft_shapes.size(); ++i) {
    if (g_.fft_shapes[i] == std::pair<int, int>(h, w)) plan = static_cast<int>(i);
  }
  if (plan < 0) {
    g_.fft_shapes.emplace_back(h, w);
    plan = static_cast<int>(g_.fft_shapes.size() - 1);
  }
  return plan;
}

kernels::Conv2dShape GraphBuilder::conv_shape(TensorRef in, int out_c, int k, int stride,
                                              Padding padding) const {
  const Dims di = desc(in);
  return kernels::Conv2dShape{.in_h = di.h,
                              .in_w = di.w,
                              .cin = in.c,
                              .out_h = conv_out(di.h, k, stride),
                              .out_w = conv_out(di.w, k, stride),
                              .cout = out_c,
                              .kh = k,
                              .kw = k,
                              .stride = stride,
                              .pad = k / 2,
                              .padding = padding};
}

Result<ConvWeights> GraphBuilder::read_conv(const ConvSource& s, int in_c, int out_c, int k) const {
  const auto co = static_cast<std::size_t>(out_c);
  PANONAV_ASSIGN_OR_RETURN(std::vector<float> oihw,
                           w_.read(s.weight, co * static_cast<std::size_t>(in_c * k * k)));
  ConvWeights cw;
  cw.weights = WeightReader::oihw_to_ohwi(oihw, out_c, in_c, k, k);
  if (!s.bias.empty()) {
    PANONAV_ASSIGN_OR_RETURN(cw.bias, w_.read(s.bias, co));
  } else if (s.zero_bias) {
    cw.bias.assign(co, 0.0f);
  }
  if (!s.bn.empty() && s.bn_scale_only) {
    std::vector<double> scale, shift;
    PANONAV_RETURN_IF_ERROR(w_.batch_norm_affine(s.bn, out_c, scale, shift));
    WeightReader::scale_conv(scale, nullptr, cw.weights, cw.bias);
  } else if (!s.bn.empty()) {
    PANONAV_RETURN_IF_ERROR(w_.fold_batch_norm(s.bn, out_c, cw.weights, cw.bias));
  }
  return cw;
}

Result<ConvWeights> GraphBuilder::read_conv_ll_gl(const std::string& f, int h) const {
  const auto hn = static_cast<std::size_t>(h);
  const auto n = hn * hn * 9;
  PANONAV_ASSIGN_OR_RETURN(std::vector<float> ll, w_.read(f + ".conv_ll.weight", n));
  PANONAV_ASSIGN_OR_RETURN(std::vector<float> gl, w_.read(f + ".conv_gl.weight", n));
  PANONAV_ASSIGN_OR_RETURN(std::vector<float> bll, w_.read(f + ".conv_ll.bias", hn));
  PANONAV_ASSIGN_OR_RETURN(std::vector<float> bgl, w_.read(f + ".conv_gl.bias", hn));
  ConvWeights cw;
  cw.weights = WeightReader::concat_inputs_ohwi(ll, gl, h, h, 3);
  cw.bias.resize(hn);
  for (std::size_t o = 0; o < hn; ++o) cw.bias[o] = bll[o] + bgl[o];
  PANONAV_RETURN_IF_ERROR(w_.fold_batch_norm(f + ".bnaf1.0", h, cw.weights, cw.bias));
  return cw;
}

Status GraphBuilder::emit_conv(std::string name, TensorRef in, TensorRef out, int k, int stride,
                               Padding padding, ConvWeights w, Act act, std::vector<float> slopes,
                               const Epilogue& ep) {
  ConvLayer layer;
  layer.shape = conv_shape(in, out.c, k, stride, padding);
  const Dims dout = desc(out);
  if (dout.h != layer.shape.out_h || dout.w != layer.shape.out_w) {
    return internal_error(name + ": output tensor is " + std::to_string(dout.h) + "x" +
                          std::to_string(dout.w) + ", the convolution gives " +
                          std::to_string(layer.shape.out_h) + "x" +
                          std::to_string(layer.shape.out_w));
  }
  layer.activation = activation(act);
  layer.residual_mode = ep.residual.valid() ? ep.mode : kernels::ResidualMode::kNone;
  layer.weights = std::move(w.weights);
  layer.bias = std::move(w.bias);
  layer.slopes = std::move(slopes);

  Op op = make_op(OpKind::kConv, std::move(name), in, out);
  op.params = ConvOpParams{static_cast<int>(g_.convs.size()), ep.residual, ep.residual_scale,
                           ep.accumulate};
  op.macs = conv_macs(layer.shape);
  g_.convs.push_back(std::move(layer));
  g_.ops.push_back(std::move(op));
  return Status::ok();
}

Status GraphBuilder::conv(const std::string& name, const ConvSource& s, const std::string& prelu,
                          TensorRef in, TensorRef out, int k, int stride, Padding padding, Act act,
                          const Epilogue& ep) {
  PANONAV_ASSIGN_OR_RETURN(ConvWeights w, read_conv(s, in.c, out.c, k));
  std::vector<float> slopes;
  if (act == Act::kPrelu) {
    PANONAV_ASSIGN_OR_RETURN(slopes, w_.read(prelu, static_cast<std::size_t>(out.c)));
  }
  return emit_conv(name, in, out, k, stride, padding, std::move(w), act, std::move(slopes), ep);
}

Result<GraphBuilder::Spectrum> GraphBuilder::spectral_conv(const std::string& s, TensorRef a) {
  const Dims d = desc(a);
  const int wf2 = 2 * (d.w / 2 + 1);  // rfft2's W / 2 + 1 complex columns, interleaved
  const int plan = fft_plan(d.h, d.w);
  TensorRef spec = new_tensor(s + ".spectrum", d.h, wf2, a.c);
  push_op(OpKind::kFftForward, s + ".rfft2", a, spec, {}, plan);
  TensorRef mid = new_tensor(s + ".mid", d.h, wf2, a.c);
  PANONAV_RETURN_IF_ERROR(conv(
      s + ".midConv", ConvSource{s + ".midConv.0.weight", s + ".midConv.0.bias", s + ".midConv.1"},
      s + ".AF2.weight", spec, mid, 1, 1, Padding::kZero, Act::kPrelu));
  return Spectrum{mid, plan};
}

void GraphBuilder::resize(const std::string& name, TensorRef in, TensorRef out,
                          kernels::ResizeMode mode, float scale_factor, bool accumulate,
                          float input_scale, TensorRef residual, float residual_scale) {
  Op op = make_op(OpKind::kResize, name, in, out);
  ResizeOpParams p;
  p.residual = residual;
  p.f32.mode = mode;
  p.f32.scale_factor = scale_factor;
  p.f32.accumulate = accumulate;
  p.f32.input_scale = input_scale;
  p.f32.residual_scale = residual_scale;
  op.params = std::move(p);
  g_.ops.push_back(std::move(op));
}

Status GraphBuilder::s8_layer(const std::string& name, TensorRef in, TensorRef out, int k,
                              int stride, Padding padding, Act act, std::vector<std::int8_t> ohwi,
                              const std::vector<float>& wscale, std::vector<std::int32_t> bias,
                              const std::vector<float>& slopes) {
  S8ConvLayer layer;
  layer.shape = conv_shape(in, out.c, k, stride, padding);
  layer.activation = activation(act);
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
      // docs/QUANTISATION.md: the requantisation s_in * s_w / s_out, and for PReLU's negative
      // side the same times the slope, so the slope costs nothing at run time.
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
  Op op = make_op(OpKind::kS8Conv, name, in, out);
  op.params = ConvOpParams{static_cast<int>(g_.s8convs.size()), {}, 1.0f, false};
  op.macs = conv_macs(layer.shape);
  g_.s8convs.push_back(std::move(layer));
  g_.ops.push_back(std::move(op));
  return Status::ok();
}

Status GraphBuilder::qconv(const std::string& name, const QSource& q, const std::string& prelu,
                           TensorRef in, TensorRef out, int k, int stride, Padding padding,
                           Act act) {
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
    return s8_layer(name, in, out, k, stride, padding, act,
                    WeightReader::oihw_to_ohwi(oihw, out.c, in.c, k, k), wscale, std::move(bias),
                    slopes);
  }
  PANONAV_ASSIGN_OR_RETURN(
      ConvWeights w, read_conv(ConvSource{q.store + ".weight", q.bias, q.bn, q.bn_scale_only, true},
                               in.c, out.c, k));
  const std::string input = td(in).params_of.empty() ? td(in).name : td(in).params_of;
  g_.quant_convs.push_back(QuantConvInfo{q.store, q.bias, q.bn, q.bn_scale_only, input, "",
                                         td(out).name, act == Act::kPrelu ? prelu : ""});
  return emit_conv(name, in, out, k, stride, padding, std::move(w), act, std::move(slopes), {});
}

Status GraphBuilder::add(const std::string& name, TensorRef a, TensorRef b, float alpha, bool relu,
                         TensorRef out) {
  Op op = make_op(OpKind::kAdd, name, a, out, b);
  AddOpParams& p = op.params.emplace<AddOpParams>();
  p.alpha = alpha;
  p.relu = relu;
  if (quantised_weights()) {
    const TensorDesc &ta = td(a), &tb = td(b), &to = td(out);
    Result<kernels::S8AddMultipliers> m = kernels::s8_add_multipliers(
        double(ta.scale) / double(to.scale), double(alpha) * double(tb.scale) / double(to.scale));
    if (!m.is_ok()) {
      return invalid_argument(src() + ": add '" + name + "' into tensor '" + to.name +
                              "': " + m.status().message());
    }
    p.s8.a_zero_point = ta.zero_point;
    p.s8.b_zero_point = tb.zero_point;
    p.s8.a_multiplier = m->a_multiplier;
    p.s8.b_multiplier = m->b_multiplier;
    p.s8.rshift = m->rshift;
    p.s8.out_zero_point = to.zero_point;
    p.s8.qmin = relu ? std::max(-128, to.zero_point) : -128;
  }
  g_.ops.push_back(std::move(op));
  return Status::ok();
}

Status GraphBuilder::prelu_add(const std::string& name, TensorRef a, std::vector<float> slopes,
                               TensorRef b, TensorRef out) {
  Op op = make_op(OpKind::kPreluAdd, name, a, out, b);
  PreluAddOpParams& p = op.params.emplace<PreluAddOpParams>();
  if (quantised_weights()) {
    const TensorDesc &ta = td(a), &tb = td(b), &to = td(out);
    p.s8_neg.assign(slopes.size(), 0);
    const Status st = kernels::s8_prelu_add_params(
        ta.scale, ta.zero_point, slopes.data(), static_cast<int>(slopes.size()), tb.scale,
        tb.zero_point, to.scale, to.zero_point, p.s8_neg.data(), &p.s8);
    if (!st.is_ok()) {
      return invalid_argument(src() + ": PReLU add '" + name + "' into tensor '" + to.name +
                              "': " + st.message());
    }
  }
  p.slopes = std::move(slopes);
  g_.ops.push_back(std::move(op));
  return Status::ok();
}

Status GraphBuilder::q_resize(const std::string& name, TensorRef in, TensorRef out,
                              kernels::ResizeMode mode, float scale_factor) {
  resize(name, in, out, mode, scale_factor, false, 1.0f);
  kernels::S8ResizeParams& s8 = g_.ops.back().as<ResizeOpParams>().s8;
  if (quantised_weights()) {
    const TensorDesc &ti = td(in), &to = td(out);
    const Status st = kernels::s8_resize_params(mode, scale_factor, ti.scale, ti.zero_point,
                                                to.scale, to.zero_point, &s8);
    if (!st.is_ok()) {
      return invalid_argument(src() + ": resize '" + name + "' into tensor '" + to.name +
                              "': " + st.message());
    }
  } else {
    s8.mode = mode;
    s8.scale_factor = scale_factor;
  }
  return Status::ok();
}

Result<Graph> GraphBuilder::finish(TensorRef logits, TensorRef depth, TensorRef labels) {
  g_.depth = depth.tensor;
  g_.logits = logits.tensor;
  g_.labels = labels.tensor;
  for (int t : {g_.depth, g_.logits, g_.labels}) {
    g_.tensors[static_cast<std::size_t>(t)].keep_to_end = true;
  }
  return std::move(g_);
}

}  // namespace panonav::nn
