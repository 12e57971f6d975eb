// SPDX-License-Identifier: Apache-2.0
// The decomposed graph's blocks (docs/QUANTISATION.md, "The int8 engine graph"): the same topology
// walk (model/fredsnet_topology.hpp) without the fp32 fusions that int8 cannot express. Residual
// epilogues become int8 adds, accumulating resizes one resize-sum, FastFC's conv_lg + outConv
// an add then a PReLU add; every tensor between operators is a named activation of the file.
// In calibration mode the same operators run in fp32 over the fp32 weights.
#include <array>
#include <climits>
#include <cstdint>
#include <utility>

#include "kernels/s8_pointwise.hpp"
#include "nn/graph_builder.hpp"

namespace panonav::nn {
namespace {

using kernels::Padding;

class DecomposedNet : public GraphNet {
 public:
  DecomposedNet(const FredsnetConfig& cfg, const Model* model, GraphMode mode)
      : GraphNet(cfg, model, mode) {}

  Result<TensorRef> input() {
    PANONAV_ASSIGN_OR_RETURN(TensorRef x, b_.act("input", cfg_.input_h, cfg_.input_w, 3));
    b_.push_op(OpKind::kNormalize, "normalize", {}, x);
    return x;
  }

  Result<TensorRef> stem(const std::string& p, TensorRef x) {
    const GraphBuilder::Dims dx = b_.desc(x);
    PANONAV_ASSIGN_OR_RETURN(TensorRef stem,
                             b_.act(p + "conv1", dx.h / 2, dx.w / 2, cfg_.stem_width));
    PANONAV_RETURN_IF_ERROR(b_.qconv(p + "conv1", QSource{p + "conv1", "", p + "bn1"}, "", x, stem,
                                     7, 2, Padding::kZero, Act::kRelu));
    return b_.max_pool(p + "maxpool", stem);
  }

  Result<TensorRef> resnet_block(const std::string& p, TensorRef in, int planes, int stride);
  Result<TensorRef> fourier_block(const std::string& p, TensorRef in);

  Result<TensorRef> down(const std::string& name, TensorRef in) {
    const GraphBuilder::Dims d = b_.desc(in);
    PANONAV_ASSIGN_OR_RETURN(TensorRef out, b_.act(name, d.h / 2, d.w / 2, in.c));
    PANONAV_RETURN_IF_ERROR(b_.q_resize(name, in, out, kernels::ResizeMode::kHalfPixel, 0.5f));
    return out;
  }

  Result<TensorRef> wconv(const std::string& p, TensorRef in, int out_c, Act act,
                          const TensorRef* skip, const std::string& alpha) {
    const int q = in.c / 4;
    PANONAV_ASSIGN_OR_RETURN(TensorRef a, circ_conv(p + ".layer1.0", in, q, 1, true, act));
    PANONAV_ASSIGN_OR_RETURN(TensorRef b, circ_conv(p + ".layer1.2", a, q, 3, true, act));
    PANONAV_ASSIGN_OR_RETURN(TensorRef c, circ_conv(p + ".layer1.4", b, out_c, 1, true, act));
    if (skip == nullptr) return c;
    float a4 = 1.0f;
    if (!alpha.empty()) {
      PANONAV_ASSIGN_OR_RETURN(a4, b_.weights().read_scalar(alpha));
    }
    const GraphBuilder::Dims dc = b_.desc(c);
    PANONAV_ASSIGN_OR_RETURN(TensorRef sum, b_.act(p + ".add", dc.h, dc.w, out_c));
    PANONAV_RETURN_IF_ERROR(b_.add(p + ".add", c, *skip, a4, false, sum));
    return sum;
  }

  Result<TensorRef> up(const std::string& p, TensorRef in, const TensorRef* skip,
                       const std::string& alpha) {
    const GraphBuilder::Dims d = b_.desc(in);
    if (skip == nullptr) {
      PANONAV_ASSIGN_OR_RETURN(TensorRef t, b_.act(p, d.h * 2, d.w * 2, in.c));
      PANONAV_RETURN_IF_ERROR(b_.q_resize(p, in, t, kernels::ResizeMode::kHalfPixel, 2.0f));
      return t;
    }
    PANONAV_ASSIGN_OR_RETURN(float a, b_.weights().read_scalar(alpha));
    const GraphBuilder::Dims ds = b_.desc(*skip);
    PANONAV_ASSIGN_OR_RETURN(TensorRef u, b_.act(p + ".resize", ds.h, ds.w, skip->c));
    PANONAV_RETURN_IF_ERROR(
        b_.q_resize(p + ".resize", in, u, kernels::ResizeMode::kHalfPixel, 2.0f));
    PANONAV_ASSIGN_OR_RETURN(TensorRef t, b_.act(p, ds.h, ds.w, skip->c));
    PANONAV_RETURN_IF_ERROR(b_.add(p, u, *skip, a, false, t));
    return t;
  }

  Result<TensorRef> head(const FredsnetHead& h, const TensorRef* const* inputs, int n);

  Status finish(TensorRef qlogits, TensorRef qdepth) {
    const int H = cfg_.input_h, W = cfg_.input_w;
    TensorRef labels = b_.new_tensor("labels", H, W, 1, DataType::kU8);
    b_.push_op(OpKind::kArgmax, "argmax", qlogits, labels);
    TensorRef logits = qlogits, depth = qdepth;
    if (b_.int8()) {
      // The API's outputs are fp32: dequantised once, after the argmax on the int8 logits.
      logits = b_.new_tensor("logits", H, W, cfg_.num_classes);
      b_.push_op(OpKind::kDequantize, "logits.dequantize", qlogits, logits);
      if (b_.td(qdepth).type == DataType::kS8) {  // not the float depth head's
        depth = b_.new_tensor("depth", H, W, 1);
        b_.push_op(OpKind::kDequantize, "depth.dequantize", qdepth, depth);
      }
    }
    PANONAV_RETURN_IF_ERROR(b_.check_activation_names());
    PANONAV_ASSIGN_OR_RETURN(graph_, b_.finish(logits, depth, labels));
    return Status::ok();
  }

 private:
  Result<TensorRef> circ_conv(const std::string& p, TensorRef in, int out_c, int k, bool bn,
                              Act act) {
    const GraphBuilder::Dims di = b_.desc(in);
    PANONAV_ASSIGN_OR_RETURN(TensorRef out, b_.act(p, di.h, di.w, out_c));
    PANONAV_RETURN_IF_ERROR(b_.qconv(p, QSource{p + ".Conv", p + ".Conv.bias", bn ? p + ".bn" : ""},
                                     p + ".prelu.weight", in, out, k, 1, Padding::kCircular, act));
    return out;
  }

  Status conv_ll_gl(const std::string& f, TensorRef in, TensorRef out);
  Status mediators(const FredsnetHead& h, const TensorRef* const* inputs, int n, bool dequantise,
                   Op& op);
  Result<TensorRef> float_depth_head(const FredsnetHead& h, const TensorRef* const* inputs, int n);
};

// The residual add (with its ReLU) is an int8 add after the last conv.
Result<TensorRef> DecomposedNet::resnet_block(const std::string& p, TensorRef in, int planes,
                                              int stride) {
  const FredsnetResnetBlock blk = fredsnet_resnet_block(cfg_, in.c, planes, stride);
  const int n = blk.count;
  const GraphBuilder::Dims o = b_.conv_dims(in, 3, stride, blk.out_c);
  TensorRef identity = in;
  if (blk.downsample) {
    PANONAV_ASSIGN_OR_RETURN(identity, b_.act(p + ".downsample", o.h, o.w, o.c));
    PANONAV_RETURN_IF_ERROR(b_.qconv(p + ".downsample",
                                     QSource{p + ".downsample.0", "", p + ".downsample.1"}, "", in,
                                     identity, 1, stride, Padding::kZero, Act::kNone));
  }
  TensorRef x = in;
  for (int i = 0; i < n; ++i) {
    const FredsnetResnetConv& c = blk.convs[static_cast<std::size_t>(i)];
    const std::string name = p + "." + c.conv;
    const GraphBuilder::Dims dy = b_.conv_dims(x, c.k, c.stride, c.out_c);
    PANONAV_ASSIGN_OR_RETURN(TensorRef y, b_.act(name, dy.h, dy.w, dy.c));
    PANONAV_RETURN_IF_ERROR(b_.qconv(name, QSource{name, "", p + "." + c.bn}, "", x, y, c.k,
                                     c.stride, Padding::kZero,
                                     i == n - 1 ? Act::kNone : Act::kRelu));
    x = y;
  }
  PANONAV_ASSIGN_OR_RETURN(TensorRef out, b_.act(p, o.h, o.w, o.c));
  PANONAV_RETURN_IF_ERROR(b_.add(p + ".add", x, identity, 1.0f, true, out));
  return out;
}

// conv_ll + conv_gl as one conv over [loc | glo] into `out`, with BN1 and PReLU(bnaf1.1).
// In int8 the two halves must share their per-channel weight scales (the quantiser quantises
// them as one group, docs/QUANTISATION.md) and their int32 biases add.
Status DecomposedNet::conv_ll_gl(const std::string& f, TensorRef in, TensorRef out) {
  const int h = out.c;
  const auto hn = static_cast<std::size_t>(h);
  const WeightReader& w = b_.weights();
  PANONAV_ASSIGN_OR_RETURN(std::vector<float> slopes, w.read(f + ".bnaf1.1.weight", hn));
  if (!b_.int8()) {
    PANONAV_ASSIGN_OR_RETURN(ConvWeights cw, b_.read_conv_ll_gl(f, h));
    const std::string input = b_.td(in).name;
    const std::string output = b_.td(out).name;
    for (const char* half : {".conv_ll", ".conv_gl"}) {
      const bool gl = half[6] == 'g';
      b_.graph().quant_convs.push_back(QuantConvInfo{f + half, f + half + ".bias", f + ".bnaf1.0",
                                                     gl, input, f + ".conv_ll+gl", output,
                                                     f + ".bnaf1.1.weight"});
    }
    return b_.emit_conv(f + ".conv_ll+gl", in, out, 3, 1, Padding::kZero, std::move(cw),
                        Act::kPrelu, std::move(slopes), {});
  }
  const auto n = hn * hn * 9;
  PANONAV_ASSIGN_OR_RETURN(std::vector<std::int8_t> ll, w.read_i8(f + ".conv_ll.qweight", n));
  PANONAV_ASSIGN_OR_RETURN(std::vector<std::int8_t> gl, w.read_i8(f + ".conv_gl.qweight", n));
  PANONAV_ASSIGN_OR_RETURN(std::vector<float> sll, w.read(f + ".conv_ll.wscale", hn));
  PANONAV_ASSIGN_OR_RETURN(std::vector<float> sgl, w.read(f + ".conv_gl.wscale", hn));
  PANONAV_ASSIGN_OR_RETURN(std::vector<std::int32_t> bll, w.read_i32(f + ".conv_ll.bias_q", hn));
  PANONAV_ASSIGN_OR_RETURN(std::vector<std::int32_t> bgl, w.read_i32(f + ".conv_gl.bias_q", hn));
  if (sll != sgl) {
    return invalid_argument(b_.src() + ": tensors '" + f + ".conv_ll.wscale' and '" + f +
                            ".conv_gl.wscale' differ; they run as one convolution and must be "
                            "quantised with one scale per output channel");
  }
  std::vector<std::int32_t> bias(hn);
  for (std::size_t o = 0; o < hn; ++o) {
    const std::int64_t sum = std::int64_t{bll[o]} + bgl[o];
    if (sum > INT32_MAX || sum < INT32_MIN) {
      return invalid_argument(b_.src() + ": '" + f + ".conv_ll.bias_q' + '" + f +
                              ".conv_gl.bias_q' overflows int32");
    }
    bias[o] = static_cast<std::int32_t>(sum);
  }
  return b_.s8_layer(f + ".conv_ll+gl", in, out, 3, 1, Padding::kZero, Act::kPrelu,
                     WeightReader::concat_inputs_ohwi(ll, gl, h, h, 3), sll, std::move(bias),
                     slopes);
}

// FastFC in the int8 graph:
//   out_loc = PReLU(conv_ll(loc) + conv_gl(glo)) + loc    one int8 conv over [loc|glo], an add
//   out_glo = PReLU(conv_lg(loc) + outConv(r)) + glo      two int8 convs, an add, a PReLU add
// where r = irfft2(midConv(rfft2(a))) + a, a = inConv(glo), is the float island (the spectral
// midConv and both FFTs in fp32, between a dequantise and a quantise).
Result<TensorRef> DecomposedNet::fourier_block(const std::string& blk, TensorRef in) {
  const std::string f = blk + ".block.0";
  const std::string s = f + ".conv_gg";
  const GraphBuilder::Dims di = b_.desc(in);
  const int c = in.c;
  const int h = c / 2;
  const int m = h / 2;
  TensorRef loc = GraphBuilder::slice(in, 0, h);
  TensorRef glo = GraphBuilder::slice(in, h, h);
  PANONAV_ASSIGN_OR_RETURN(TensorRef out, b_.act(f, di.h, di.w, c));

  PANONAV_ASSIGN_OR_RETURN(TensorRef lg1, b_.act(f + ".conv_ll+gl", di.h, di.w, h));
  PANONAV_RETURN_IF_ERROR(conv_ll_gl(f, in, lg1));
  PANONAV_RETURN_IF_ERROR(
      b_.add(f + ".add_loc", lg1, loc, 1.0f, false, GraphBuilder::slice(out, 0, h)));

  // conv_lg, scaled by BN2 (its shift rides on outConv).
  PANONAV_ASSIGN_OR_RETURN(TensorRef lg, b_.act(f + ".conv_lg", di.h, di.w, h));
  PANONAV_RETURN_IF_ERROR(
      b_.qconv(f + ".conv_lg", QSource{f + ".conv_lg", f + ".conv_lg.bias", f + ".bnaf2.0", true},
               "", loc, lg, 3, 1, Padding::kZero, Act::kNone));

  // Spectra: inConv in int8, then the float island.
  PANONAV_ASSIGN_OR_RETURN(TensorRef a, b_.act(s + ".a", di.h, di.w, m));
  PANONAV_RETURN_IF_ERROR(b_.qconv(s + ".inConv",
                                   QSource{s + ".inConv.0", s + ".inConv.0.bias", s + ".inConv.1"},
                                   s + ".AF1.weight", glo, a, 1, 1, Padding::kZero, Act::kPrelu));
  TensorRef af = a;
  if (b_.int8()) {
    af = b_.new_tensor(s + ".a.f32", di.h, di.w, m);
    b_.push_op(OpKind::kDequantize, s + ".dequantize", a, af);
  }
  PANONAV_ASSIGN_OR_RETURN(const GraphBuilder::Spectrum sp, b_.spectral_conv(s, af));
  const TensorRef mid = sp.mid;
  const int plan = sp.plan;
  TensorRef r;
  if (b_.int8()) {
    TensorRef rf = b_.new_tensor(s + ".irfft.f32", di.h, di.w, m);
    b_.push_op(OpKind::kFftInverse, s + ".irfft2", mid, rf, {}, plan);
    b_.push_op(OpKind::kAdd, s + ".add", rf, rf, af);
    PANONAV_ASSIGN_OR_RETURN(r, b_.act(s + ".irfft", di.h, di.w, m));
    b_.push_op(OpKind::kQuantize, s + ".quantize", rf, r);
  } else {
    PANONAV_ASSIGN_OR_RETURN(r, b_.act(s + ".irfft", di.h, di.w, m));
    b_.push_op(OpKind::kFftInverse, s + ".irfft2", mid, r, {}, plan);
    b_.push_op(OpKind::kAdd, s + ".add", r, r, a);
  }

  // outConv with BN2 folded (scale and shift), then the sum, PReLU and + glo.
  PANONAV_ASSIGN_OR_RETURN(TensorRef oc, b_.act(s + ".outConv", di.h, di.w, h));
  PANONAV_RETURN_IF_ERROR(b_.qconv(s + ".outConv",
                                   QSource{s + ".outConv", s + ".outConv.bias", f + ".bnaf2.0"}, "",
                                   r, oc, 1, 1, Padding::kZero, Act::kNone));
  PANONAV_ASSIGN_OR_RETURN(TensorRef pre, b_.act(f + ".bnaf2", di.h, di.w, h));
  PANONAV_RETURN_IF_ERROR(b_.add(f + ".add_glo_pre", lg, oc, 1.0f, false, pre));
  PANONAV_ASSIGN_OR_RETURN(std::vector<float> slopes2,
                           b_.weights().read(f + ".bnaf2.1.weight", static_cast<std::size_t>(h)));
  PANONAV_RETURN_IF_ERROR(
      b_.prelu_add(f + ".add_glo", pre, std::move(slopes2), glo, GraphBuilder::slice(out, h, h)));
  return out;
}

// A head's ScaleMediators into the inputs and scalars of its resize-sum `op`; `dequantise`:
// each mediator's output dequantised at its own resolution, for a float head.
Status DecomposedNet::mediators(const FredsnetHead& h, const TensorRef* const* inputs, int n,
                                bool dequantise, Op& op) {
  const std::string p = h.prefix;
  for (int i = 0; i < n; ++i) {
    const std::string k = std::to_string(i);
    PANONAV_ASSIGN_OR_RETURN(const float alpha, b_.head_alpha(p, i));
    PANONAV_ASSIGN_OR_RETURN(TensorRef m, wconv(p + ".ScaleMediator." + k + ".0", *inputs[i],
                                                cfg_.head_width, h.mediator_act, nullptr, ""));
    if (dequantise) {
      const GraphBuilder::Dims dm = b_.desc(m);
      const std::string mname = b_.td(m).name;
      TensorRef mf = b_.new_tensor(mname + ".f32", dm.h, dm.w, m.c);
      b_.push_op(OpKind::kDequantize, mname + ".dequantize", m, mf);
      m = mf;
    }
    ResizeSumOpParams& rs = op.as<ResizeSumOpParams>();
    rs.inputs.push_back(m);
    rs.alphas.push_back(alpha);
  }
  return Status::ok();
}

// The mediators (int8), then one fused resize-and-sum into P.sum, requantised once (as the
// fp32 graph accumulates its resizes): sum = up(m_0) + sum_i alpha_i * up(m_i).
Result<TensorRef> DecomposedNet::head(const FredsnetHead& h, const TensorRef* const* inputs,
                                      int n) {
  const std::string p = h.prefix;
  if (b_.int8() && h.depth && cfg_.quantisation.depth_head == DepthHeadPrecision::kFloat) {
    return float_depth_head(h, inputs, n);
  }
  Op op = GraphBuilder::make_op(OpKind::kResizeSum, p + ".sum", {}, {});
  op.params = ResizeSumOpParams{};
  PANONAV_RETURN_IF_ERROR(mediators(h, inputs, n, false, op));
  PANONAV_ASSIGN_OR_RETURN(TensorRef sum,
                           b_.act(p + ".sum", cfg_.input_h, cfg_.input_w, cfg_.head_width));
  op.out = sum;
  ResizeSumOpParams& rs = op.as<ResizeSumOpParams>();
  rs.s8.mode = kernels::ResizeMode::kAlignCorners;
  if (b_.quantised_weights()) {
    std::vector<float> scales;
    std::vector<std::int32_t> zps;
    for (TensorRef m : rs.inputs) {
      scales.push_back(b_.td(m).scale);
      zps.push_back(b_.td(m).zero_point);
    }
    const Status st = kernels::s8_resize_sum_params(
        kernels::ResizeMode::kAlignCorners, 0.0f, static_cast<int>(rs.inputs.size()), scales.data(),
        zps.data(), rs.alphas.data(), b_.td(sum).scale, b_.td(sum).zero_point, &rs.s8);
    if (!st.is_ok()) {
      return invalid_argument(b_.src() + ": resize sum into tensor '" + p +
                              ".sum': " + st.message());
    }
  }
  b_.graph().ops.push_back(std::move(op));
  return circ_conv(p + h.out_conv, sum, h.out_channels, 3, h.out_bn, Act::kRelu);
}

// The depth head with "depth_head": "float": int8 mediators, each dequantised at its own low
// resolution, then the resize-sum and outDepthConv in fp32. outDepthConv's int8-stored weights
// are used as real values (qweight * wscale; bias_q at the scale s_sum * wscale, s_sum from
// the file's DepthEstimator.sum entry), so the file layout does not change; only the sum and
// the depth stay fp32.
Result<TensorRef> DecomposedNet::float_depth_head(const FredsnetHead& h,
                                                  const TensorRef* const* inputs, int n) {
  const std::string p = h.prefix;
  const int H = cfg_.input_h, W = cfg_.input_w;
  const WeightReader& w = b_.weights();
  Op op = GraphBuilder::make_op(OpKind::kResizeSum, p + ".sum", {}, {});
  op.params = ResizeSumOpParams{};
  PANONAV_RETURN_IF_ERROR(mediators(h, inputs, n, true, op));
  TensorRef sum = b_.new_tensor(p + ".sum", H, W, cfg_.head_width);
  op.out = sum;
  b_.graph().ops.push_back(std::move(op));
  const std::string c = p + h.out_conv;
  b_.add_float_key(p + ".sum");
  b_.add_float_key(c);
  float s_sum = 1.0f;
  if (w.has_weights()) {
    const ActivationQuant* a = cfg_.quantisation.find(p + ".sum");
    if (a == nullptr) {
      return not_found(b_.src() + ": quantisation.activations has no entry for tensor '" + p +
                       ".sum' (the scale of outDepthConv's bias)");
    }
    s_sum = a->scale;
  }
  const auto nw = static_cast<std::size_t>(cfg_.head_width) * 9;
  PANONAV_ASSIGN_OR_RETURN(std::vector<std::int8_t> q, w.read_i8(c + ".Conv.qweight", nw));
  PANONAV_ASSIGN_OR_RETURN(std::vector<float> ws, w.read(c + ".Conv.wscale", 1));
  PANONAV_ASSIGN_OR_RETURN(std::vector<std::int32_t> bq, w.read_i32(c + ".Conv.bias_q", 1));
  std::vector<float> oihw(nw);
  for (std::size_t i = 0; i < nw; ++i) oihw[i] = static_cast<float>(q[i]) * ws[0];
  ConvWeights cw;
  cw.weights = WeightReader::oihw_to_ohwi(oihw, 1, cfg_.head_width, 3, 3);
  cw.bias = {static_cast<float>(static_cast<double>(bq[0]) * double(s_sum) * double(ws[0]))};
  TensorRef depth = b_.new_tensor("depth", H, W, 1);
  PANONAV_RETURN_IF_ERROR(
      b_.emit_conv(c, sum, depth, 3, 1, Padding::kCircular, std::move(cw), Act::kRelu, {}, {}));
  return depth;
}

}  // namespace

Result<Graph> build_decomposed_graph(const FredsnetConfig& cfg, const Model* model,
                                     GraphMode mode) {
  DecomposedNet net(cfg, model, mode);
  PANONAV_RETURN_IF_ERROR(walk_fredsnet(cfg, net));
  return net.take();
}

}  // namespace panonav::nn
