// SPDX-License-Identifier: Apache-2.0
// The fused fp32 graph's blocks (the rewrites listed in fredsnet_builder.hpp): what each block
// of the topology walk (model/fredsnet_topology.hpp) becomes when every BatchNorm, residual
// add and learned-scalar add can ride on a convolution or resize epilogue.
#include <array>
#include <utility>

#include "nn/graph_builder.hpp"

namespace panonav::nn {
namespace {

using kernels::Padding;
using kernels::ResidualMode;

class FusedNet : public GraphNet {
 public:
  FusedNet(const FredsnetConfig& cfg, const Model* model)
      : GraphNet(cfg, model, GraphMode::kFp32) {}

  Result<TensorRef> input() {
    TensorRef x = b_.new_tensor("input", cfg_.input_h, cfg_.input_w, 3);
    b_.push_op(OpKind::kNormalize, "normalize", {}, x);
    return x;
  }

  Result<TensorRef> stem(const std::string& p, TensorRef x) {
    const GraphBuilder::Dims dx = b_.desc(x);
    TensorRef stem = b_.new_tensor(p + "conv1", dx.h / 2, dx.w / 2, cfg_.stem_width);
    PANONAV_RETURN_IF_ERROR(b_.conv(p + "conv1", ConvSource{p + "conv1.weight", "", p + "bn1"}, "",
                                    x, stem, 7, 2, Padding::kZero, Act::kRelu));
    return b_.max_pool(p + "maxpool", stem);
  }

  Result<TensorRef> resnet_block(const std::string& p, TensorRef in, int planes, int stride);
  Result<TensorRef> fourier_block(const std::string& p, TensorRef in);

  Result<TensorRef> down(const std::string& name, TensorRef in) {
    const GraphBuilder::Dims d = b_.desc(in);
    TensorRef out = b_.new_tensor(name, d.h / 2, d.w / 2, in.c);
    b_.resize(name, in, out, kernels::ResizeMode::kHalfPixel, 0.5f, false, 1.0f);
    return out;
  }

  // The skip add is convB's epilogue: out = PReLU(conv) + alpha * skip.
  Result<TensorRef> wconv(const std::string& p, TensorRef in, int out_c, Act act,
                          const TensorRef* skip, const std::string& alpha) {
    Epilogue ep;
    if (skip != nullptr) {
      ep.mode = ResidualMode::kAfterActivation;
      ep.residual = *skip;
      if (!alpha.empty()) {
        PANONAV_ASSIGN_OR_RETURN(ep.residual_scale, b_.weights().read_scalar(alpha));
      }
    }
    return wconv_into(p, in, out_c, act, ep);
  }

  // The skip add is the upsample's epilogue: out = up(in) + alpha * skip.
  Result<TensorRef> up(const std::string& p, TensorRef in, const TensorRef* skip,
                       const std::string& alpha) {
    const GraphBuilder::Dims d = b_.desc(in);
    if (skip == nullptr) {
      TensorRef t = b_.new_tensor(p, d.h * 2, d.w * 2, in.c);
      b_.resize(p, in, t, kernels::ResizeMode::kHalfPixel, 2.0f, false, 1.0f);
      return t;
    }
    PANONAV_ASSIGN_OR_RETURN(float a, b_.weights().read_scalar(alpha));
    const GraphBuilder::Dims ds = b_.desc(*skip);
    TensorRef t = b_.new_tensor(p, ds.h, ds.w, skip->c);
    b_.resize(p, in, t, kernels::ResizeMode::kHalfPixel, 2.0f, false, 1.0f, *skip, a);
    return t;
  }

  // Mediators to head_width, upsampled (align_corners) to full size by accumulating resizes.
  Result<TensorRef> head(const FredsnetHead& h, const TensorRef* const* inputs, int n) {
    const std::string p = h.prefix;
    TensorRef sum = b_.new_tensor(p + ".sum", cfg_.input_h, cfg_.input_w, cfg_.head_width);
    for (int i = 0; i < n; ++i) {
      const std::string k = std::to_string(i);
      PANONAV_ASSIGN_OR_RETURN(const float alpha, b_.head_alpha(p, i));
      PANONAV_ASSIGN_OR_RETURN(TensorRef m, wconv_into(p + ".ScaleMediator." + k + ".0", *inputs[i],
                                                       cfg_.head_width, h.mediator_act, {}));
      b_.resize(p + ".ScaleMediator." + k + ".1", m, sum, kernels::ResizeMode::kAlignCorners, 0.0f,
                i > 0, alpha);
    }
    return circ_conv(p + h.out_conv, sum, h.out_channels, 3, h.out_bn, Act::kRelu, {});
  }

  Status finish(TensorRef logits, TensorRef depth) {
    TensorRef labels = b_.new_tensor("labels", cfg_.input_h, cfg_.input_w, 1, DataType::kU8);
    b_.push_op(OpKind::kArgmax, "argmax", logits, labels);
    PANONAV_ASSIGN_OR_RETURN(graph_, b_.finish(logits, depth, labels));
    return Status::ok();
  }

 private:
  Result<TensorRef> circ_conv(const std::string& p, TensorRef in, int out_c, int k, bool bn,
                              Act act, const Epilogue& ep) {
    const GraphBuilder::Dims di = b_.desc(in);
    TensorRef out = b_.new_tensor(p, di.h, di.w, out_c);
    PANONAV_RETURN_IF_ERROR(
        b_.conv(p, ConvSource{p + ".Conv.weight", p + ".Conv.bias", bn ? p + ".bn" : ""},
                p + ".prelu.weight", in, out, k, 1, Padding::kCircular, act, ep));
    return out;
  }

  Result<TensorRef> wconv_into(const std::string& p, TensorRef in, int out_c, Act act,
                               const Epilogue& ep) {
    const int q = in.c / 4;
    PANONAV_ASSIGN_OR_RETURN(TensorRef a, circ_conv(p + ".layer1.0", in, q, 1, true, act, {}));
    PANONAV_ASSIGN_OR_RETURN(TensorRef b, circ_conv(p + ".layer1.2", a, q, 3, true, act, {}));
    return circ_conv(p + ".layer1.4", b, out_c, 1, true, act, ep);
  }

  Status spectra(const std::string& f, TensorRef glo, TensorRef out);
};

// The residual add and its ReLU are the last conv's epilogue (add before the activation).
Result<TensorRef> FusedNet::resnet_block(const std::string& p, TensorRef in, int planes,
                                         int stride) {
  const FredsnetResnetBlock blk = fredsnet_resnet_block(cfg_, in.c, planes, stride);
  const int n = blk.count;
  const GraphBuilder::Dims o = b_.conv_dims(in, 3, stride, blk.out_c);
  TensorRef identity = in;
  if (blk.downsample) {
    identity = b_.new_tensor(p + ".downsample", o.h, o.w, o.c);
    PANONAV_RETURN_IF_ERROR(b_.conv(p + ".downsample",
                                    ConvSource{p + ".downsample.0.weight", "", p + ".downsample.1"},
                                    "", in, identity, 1, stride, Padding::kZero, Act::kNone));
  }
  Epilogue ep;
  ep.residual = identity;
  ep.mode = ResidualMode::kBeforeActivation;
  TensorRef out = b_.new_tensor(p, o.h, o.w, o.c);
  TensorRef x = in;
  for (int i = 0; i < n; ++i) {
    const FredsnetResnetConv& c = blk.convs[static_cast<std::size_t>(i)];
    const std::string name = p + "." + c.conv;
    const GraphBuilder::Dims dy = b_.conv_dims(x, c.k, c.stride, c.out_c);
    const bool last = i == n - 1;
    TensorRef y = last ? out : b_.new_tensor(name, dy.h, dy.w, dy.c);
    PANONAV_RETURN_IF_ERROR(b_.conv(name, ConvSource{name + ".weight", "", p + "." + c.bn}, "", x,
                                    y, c.k, c.stride, Padding::kZero, Act::kRelu,
                                    last ? ep : Epilogue{}));
    x = y;
  }
  return out;
}

// Spectra(h) on `glo`, accumulated (through outConv) onto `out`, which already holds the
// BN-scaled conv_lg(loc); `out` then gets PReLU(AF2 of FastFC) and the + glo residual.
Status FusedNet::spectra(const std::string& f, TensorRef glo, TensorRef out) {
  const std::string s = f + ".conv_gg";
  const GraphBuilder::Dims dg = b_.desc(glo);
  const int h = glo.c;
  const int m = h / 2;
  TensorRef a = b_.new_tensor(s + ".a", dg.h, dg.w, m);
  PANONAV_RETURN_IF_ERROR(b_.conv(
      s + ".inConv", ConvSource{s + ".inConv.0.weight", s + ".inConv.0.bias", s + ".inConv.1"},
      s + ".AF1.weight", glo, a, 1, 1, Padding::kZero, Act::kPrelu));
  PANONAV_ASSIGN_OR_RETURN(const GraphBuilder::Spectrum mid, b_.spectral_conv(s, a));
  TensorRef r = b_.new_tensor(s + ".irfft", dg.h, dg.w, m);
  b_.push_op(OpKind::kFftInverse, s + ".irfft2", mid.mid, r, {}, mid.plan);
  b_.push_op(OpKind::kAdd, s + ".add", r, r, a);

  // outConv with FastFC's bnaf2 folded whole: conv_lg carries only its scale, so this
  // accumulating conv carries the BN shift, b' = (b_out - mean) k + beta.
  Epilogue ep;
  ep.accumulate = true;
  ep.residual = glo;
  ep.mode = ResidualMode::kAfterActivation;
  return b_.conv(s + ".outConv",
                 ConvSource{s + ".outConv.weight", s + ".outConv.bias", f + ".bnaf2.0"},
                 f + ".bnaf2.1.weight", r, out, 1, 1, Padding::kZero, Act::kPrelu, ep);
}

Result<TensorRef> FusedNet::fourier_block(const std::string& blk, TensorRef in) {
  const std::string f = blk + ".block.0";
  const GraphBuilder::Dims di = b_.desc(in);
  const int c = in.c;
  const int h = c / 2;
  TensorRef loc = GraphBuilder::slice(in, 0, h);
  TensorRef glo = GraphBuilder::slice(in, h, h);
  TensorRef out = b_.new_tensor(f, di.h, di.w, c);

  // out_loc = PReLU(BN1(conv_ll(loc) + conv_gl(glo))) + loc, as one conv over [loc | glo].
  {
    PANONAV_ASSIGN_OR_RETURN(ConvWeights w, b_.read_conv_ll_gl(f, h));
    PANONAV_ASSIGN_OR_RETURN(std::vector<float> slopes,
                             b_.weights().read(f + ".bnaf1.1.weight", static_cast<std::size_t>(h)));
    Epilogue ep;
    ep.residual = loc;
    ep.mode = ResidualMode::kAfterActivation;
    PANONAV_RETURN_IF_ERROR(b_.emit_conv(f + ".conv_ll+gl", in, GraphBuilder::slice(out, 0, h), 3,
                                         1, Padding::kZero, std::move(w), Act::kPrelu,
                                         std::move(slopes), ep));
  }
  // out_glo = PReLU(BN2(conv_gg(glo) + conv_lg(loc))) + glo: conv_lg scaled by BN2 only, its
  // shift carried by the accumulating outConv in spectra().
  PANONAV_RETURN_IF_ERROR(b_.conv(
      f + ".conv_lg", ConvSource{f + ".conv_lg.weight", f + ".conv_lg.bias", f + ".bnaf2.0", true},
      "", loc, GraphBuilder::slice(out, h, h), 3, 1, Padding::kZero, Act::kNone));
  PANONAV_RETURN_IF_ERROR(spectra(f, glo, GraphBuilder::slice(out, h, h)));
  return out;
}

}  // namespace

Result<Graph> build_fused_graph(const FredsnetConfig& cfg, const Model* model) {
  FusedNet net(cfg, model);
  PANONAV_RETURN_IF_ERROR(walk_fredsnet(cfg, net));
  return net.take();
}

}  // namespace panonav::nn
