// SPDX-License-Identifier: Apache-2.0
// The tensor list of MODEL_FORMAT.md: the published PyTorch names and shapes of exactly the
// parameters the forward pass reads. Order follows the forward pass (backbone, encoder,
// decoder, semantic head, depth head); inside a module it follows PyTorch's registration
// order, which is also the order of the module's state_dict.
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "panonav/model.hpp"

namespace panonav {
namespace {

enum class Act : std::uint8_t { kNone, kRelu, kPrelu };

class TensorList {
 public:
  void add(std::string name, std::vector<std::int64_t> shape) {
    out_.push_back(TensorSpec{std::move(name), std::move(shape)});
  }

  void batch_norm(const std::string& p, std::int64_t n) {
    for (const char* field : {".weight", ".bias", ".running_mean", ".running_var"}) {
      add(p + field, {n});
    }
  }

  // CircConv: the unused bn/prelu that every CircConv owns are not stored.
  void circ_conv(const std::string& p, std::int64_t in, std::int64_t out, std::int64_t k, Act act,
                 bool bn) {
    add(p + ".Conv.weight", {out, in, k, k});
    add(p + ".Conv.bias", {out});
    if (bn) batch_norm(p + ".bn", out);
    if (act == Act::kPrelu) add(p + ".prelu.weight", {out});
  }

  void wconv(const std::string& p, std::int64_t in, std::int64_t out, Act act) {
    const std::int64_t q = in / 4;
    circ_conv(p + ".layer1.0", in, q, 1, act, true);
    circ_conv(p + ".layer1.2", q, q, 3, act, true);
    circ_conv(p + ".layer1.4", q, out, 1, act, true);
  }

  // Spectra keeps AF1/AF2 and drops their duplicates inConv.2/midConv.2.
  void spectra(const std::string& p, std::int64_t c) {
    const std::int64_t m = c / 2;
    add(p + ".inConv.0.weight", {m, c, 1, 1});
    add(p + ".inConv.0.bias", {m});
    batch_norm(p + ".inConv.1", m);
    add(p + ".AF1.weight", {m});
    add(p + ".midConv.0.weight", {m, m, 1, 1});
    add(p + ".midConv.0.bias", {m});
    batch_norm(p + ".midConv.1", m);
    add(p + ".AF2.weight", {m});
    add(p + ".outConv.weight", {c, m, 1, 1});
    add(p + ".outConv.bias", {c});
  }

  // FastFC keeps bnaf1.1/bnaf2.1 and drops their duplicates AF1/AF2.
  void fast_fc(const std::string& p, std::int64_t c) {
    const std::int64_t h = c / 2;
    for (const char* conv : {".conv_ll", ".conv_lg", ".conv_gl"}) {
      add(p + conv + ".weight", {h, h, 3, 3});
      add(p + conv + ".bias", {h});
    }
    spectra(p + ".conv_gg", h);
    batch_norm(p + ".bnaf1.0", h);
    add(p + ".bnaf1.1.weight", {h});
    batch_norm(p + ".bnaf2.0", h);
    add(p + ".bnaf2.1.weight", {h});
  }

  void fourier_block(const std::string& p, std::int64_t c) { fast_fc(p + ".block.0", c); }

  void backbone(const FredsnetConfig& cfg) {
    const std::string p = "feature_extractor.encoder.";
    const bool bottleneck = cfg.backbone == Backbone::kResNet50;
    const int blocks18[4] = {2, 2, 2, 2};
    const int blocks34[4] = {3, 4, 6, 3};
    const int* blocks = cfg.backbone == Backbone::kResNet18 ? blocks18 : blocks34;
    const std::int64_t e = cfg.expansion();

    add(p + "conv1.weight", {cfg.stem_width, 3, 7, 7});
    batch_norm(p + "bn1", cfg.stem_width);
    std::int64_t in = cfg.stem_width;
    for (int s = 0; s < 4; ++s) {
      const std::int64_t planes = cfg.stage_planes[static_cast<std::size_t>(s)];
      const std::int64_t out = planes * e;
      for (int b = 0; b < blocks[s]; ++b) {
        const std::string q = p + "layer" + std::to_string(s + 1) + "." + std::to_string(b) + ".";
        const bool strided = s > 0 && b == 0;
        if (bottleneck) {
          add(q + "conv1.weight", {planes, in, 1, 1});
          batch_norm(q + "bn1", planes);
          add(q + "conv2.weight", {planes, planes, 3, 3});
          batch_norm(q + "bn2", planes);
          add(q + "conv3.weight", {out, planes, 1, 1});
          batch_norm(q + "bn3", out);
        } else {
          add(q + "conv1.weight", {planes, in, 3, 3});
          batch_norm(q + "bn1", planes);
          add(q + "conv2.weight", {planes, planes, 3, 3});
          batch_norm(q + "bn2", planes);
        }
        if (b == 0 && (strided || in != out)) {
          add(q + "downsample.0.weight", {out, in, 1, 1});
          batch_norm(q + "downsample.1", out);
        }
        in = out;
      }
    }
  }

  void network(const FredsnetConfig& cfg) {
    backbone(cfg);
    const std::int64_t f[4] = {cfg.feature_width(0), cfg.feature_width(1), cfg.feature_width(2),
                               cfg.feature_width(3)};
    const std::int64_t d5 = cfg.decoder_tail[0];
    const std::int64_t d6 = cfg.decoder_tail[1];
    const std::int64_t head = cfg.head_width;

    for (int i = 0; i < 4; ++i) {
      const std::string n = std::to_string(i + 1);
      fourier_block("Encoder.FB" + n, f[i]);
      wconv("Encoder.convB" + n, f[i], i < 3 ? f[i + 1] : cfg.latent, Act::kPrelu);
    }

    // d_k = FB_k(convB_k(prev) + alpha_k * f_k): conv, then the skip's scale, then the block.
    std::int64_t prev = cfg.latent;
    for (int i = 3; i >= 0; --i) {
      const std::string n = std::to_string(i + 1);
      wconv("Decoder.convB" + n, prev, f[i], Act::kPrelu);
      add("Decoder.alpha" + n, {1});
      fourier_block("Decoder.FB" + n, f[i]);
      prev = f[i];
    }
    wconv("Decoder.U1.0", f[0], d5, Act::kPrelu);
    fourier_block("Decoder.U1.2", d5);
    wconv("Decoder.U2.0", d5, d6, Act::kPrelu);
    fourier_block("Decoder.U2.2", d6);

    // d1..d6 widths; the semantic head reads d2..d6, the depth head d4..d6.
    const std::int64_t d[6] = {f[3], f[2], f[1], f[0], d5, d6};
    for (int i = 0; i < 5; ++i) {
      wconv("SemanticSegmentator.ScaleMediator." + std::to_string(i) + ".0", d[i + 1], head,
            Act::kRelu);
    }
    for (int i = 1; i <= 4; ++i) add("SemanticSegmentator.alphas." + std::to_string(i), {1});
    circ_conv("SemanticSegmentator.outSemanticConv", head, cfg.num_classes, 3, Act::kRelu, true);

    for (int i = 0; i < 3; ++i) {
      wconv("DepthEstimator.ScaleMediator." + std::to_string(i) + ".0", d[i + 3], head,
            Act::kPrelu);
    }
    for (int i = 1; i <= 2; ++i) add("DepthEstimator.alphas." + std::to_string(i), {1});
    circ_conv("DepthEstimator.outDepthConv", head, 1, 3, Act::kRelu, false);
  }

  std::vector<TensorSpec> take() { return std::move(out_); }

 private:
  std::vector<TensorSpec> out_;
};

}  // namespace

namespace {

bool ends_with(const std::string& s, std::string_view tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

std::string strip(const std::string& s, std::string_view tail) {
  return s.substr(0, s.size() - tail.size());
}

// Spectral convolutions of a float island keep their fp32 tensors (and their BatchNorm).
bool in_float_island(const std::string& name, const FredsnetConfig& config) {
  return config.quantisation.spectral == "float" &&
         name.find(".conv_gg.midConv.") != std::string::npos;
}

// The fp32 list rewritten to the int8 layout of docs/MODEL_FORMAT.md.
std::vector<TensorSpec> int8_tensors(std::vector<TensorSpec> fp32, const FredsnetConfig& config) {
  std::set<std::string> convs, bns;  // prefixes
  for (const TensorSpec& t : fp32) {
    if (in_float_island(t.name, config)) continue;
    if (ends_with(t.name, ".weight") && t.shape.size() == 4) convs.insert(strip(t.name, ".weight"));
    if (ends_with(t.name, ".running_mean")) bns.insert(strip(t.name, ".running_mean"));
  }
  std::vector<TensorSpec> out;
  for (TensorSpec& t : fp32) {
    const std::size_t dot = t.name.rfind('.');
    const std::string prefix = t.name.substr(0, dot);
    if (bns.count(prefix) != 0) continue;  // folded into its convolution(s)
    if (convs.count(prefix) != 0) {
      if (ends_with(t.name, ".bias")) continue;  // bias_q carries it
      const std::int64_t o = t.shape[0];
      out.push_back(TensorSpec{prefix + ".qweight", t.shape, DType::kI8});
      out.push_back(TensorSpec{prefix + ".wscale", {o}, DType::kF32});
      out.push_back(TensorSpec{prefix + ".bias_q", {o}, DType::kI32});
      continue;
    }
    out.push_back(std::move(t));
  }
  return out;
}

}  // namespace

std::vector<TensorSpec> expected_tensors(const FredsnetConfig& config) {
  TensorList list;
  list.network(config);
  if (config.is_int8()) return int8_tensors(list.take(), config);
  return list.take();
}

}  // namespace panonav
