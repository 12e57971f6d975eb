// SPDX-License-Identifier: Apache-2.0
#include "nn/fredsnet_builder.hpp"

#include <string>
#include <utility>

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
  Builder(const FredsnetConfig& cfg, const Model* model) : cfg_(cfg), w_(model) {}

  Result<Graph> build();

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
    d.bytes = type == DataType::kU8 ? elems : elems * sizeof(float);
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

  const FredsnetConfig& cfg_;
  WeightReader w_;
  Graph g_;
};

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
  TensorRef stem = new_tensor(p + "conv1", dx.h / 2, dx.w / 2, cfg_.stem_width);
  PANONAV_RETURN_IF_ERROR(conv(p + "conv1", p + "conv1.weight", "", p + "bn1", "", x, stem, 7, 2,
                               Padding::kZero, Act::kRelu));
  TensorRef pooled = new_tensor(p + "maxpool", dx.h / 4, dx.w / 4, cfg_.stem_width);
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
      PANONAV_ASSIGN_OR_RETURN(
          t, resnet_block(name, t, cfg_.stage_planes[static_cast<std::size_t>(s)], stride));
    }
    features[static_cast<std::size_t>(s)] = t;
  }
  return features;
}

Result<Graph> Builder::build() {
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
      PANONAV_ASSIGN_OR_RETURN(TensorRef m,
                               wconv(p + ".ScaleMediator." + n, inputs[i], cfg_.head_width, act));
      resize(p + ".ScaleMediator." + n + ".up", m, sum, kernels::ResizeMode::kAlignCorners, 0.0f,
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

}  // namespace

Result<Graph> build_fredsnet(const FredsnetConfig& config, const Model* model) {
  Builder b(config, model);
  return b.build();
}

}  // namespace panonav::nn
