// SPDX-License-Identifier: Apache-2.0
// The FreDSNet topology of docs/FREDSNET.md ("Topology"), written once: the blocks of the forward
// pass in order, each named by its published module prefix (docs/MODEL_FORMAT.md). What a block
// becomes is the visitor's business: the tensor list of the checkpoint (fredsnet_tensors.cpp),
// the fused fp32 graph or the decomposed int8 / calibration graph (src/nn). Keeping one walk
// is what keeps the three in step when the network changes.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

#include "panonav/model.hpp"
#include "panonav/status.hpp"

namespace panonav {

enum class FredsnetAct : std::uint8_t { kNone, kRelu, kPrelu };

// One head: ScaleMediators over `inputs` (d1..d6 indices), their learned-scalar sum at full
// resolution, then one CircConv.
struct FredsnetHead {
  const char* prefix;
  const char* out_conv;  // below prefix
  FredsnetAct mediator_act;
  int out_channels;
  bool out_bn;
  bool depth;  // the depth head, which an int8 file may keep in fp32 (docs/QUANTISATION.md)
};

// ResNet stage depths; ResNet-50 has ResNet-34's with bottleneck blocks.
inline const std::array<int, 4>& fredsnet_stage_blocks(Backbone b) {
  static constexpr std::array<int, 4> k18 = {2, 2, 2, 2};
  static constexpr std::array<int, 4> k34 = {3, 4, 6, 3};
  return b == Backbone::kResNet18 ? k18 : k34;
}

// One convolution of a ResNet block (BasicBlock or Bottleneck), with BatchNorm `bn` after it;
// every one but the last is followed by ReLU, the last by the residual add and then ReLU.
struct FredsnetResnetConv {
  const char* conv;
  const char* bn;
  int k, stride, out_c;
};

// One ResNet block: its convolutions in order, and whether it has a downsample (1x1 conv of
// stride `stride` and BN), which it has when the stride or the width changes.
struct FredsnetResnetBlock {
  std::array<FredsnetResnetConv, 3> convs{};
  int count = 0;
  int out_c = 0;
  bool downsample = false;
};

inline FredsnetResnetBlock fredsnet_resnet_block(const FredsnetConfig& cfg, int in_c, int planes,
                                                 int stride) {
  FredsnetResnetBlock b;
  b.out_c = planes * cfg.expansion();
  b.downsample = stride != 1 || in_c != b.out_c;
  if (cfg.backbone == Backbone::kResNet50) {
    b.convs = {{{"conv1", "bn1", 1, 1, planes},
                {"conv2", "bn2", 3, stride, planes},
                {"conv3", "bn3", 1, 1, b.out_c}}};
    b.count = 3;
  } else {
    b.convs = {{{"conv1", "bn1", 3, stride, planes}, {"conv2", "bn2", 3, 1, b.out_c}, {}}};
    b.count = 2;
  }
  return b;
}

// Walks the network through `net`, whose value type Net::Value is what flows between blocks (a
// tensor of the graph, or only its channel count for the tensor list). Net provides, with
// V = Net::Value:
//   Result<V> input();
//   Result<V> stem(const std::string& prefix, V x);                    conv1, bn1, maxpool
//   Result<V> resnet_block(const std::string& p, V in, int planes, int stride);
//   Result<V> fourier_block(const std::string& p, V in);
//   Result<V> down(const std::string& p, V in);                        half-pixel resize x0.5
//   Result<V> wconv(const std::string& p, V in, int out_c, FredsnetAct act, const V* skip,
//                   const std::string& alpha);      + alpha * skip if skip ("" alpha: 1)
//   Result<V> up(const std::string& p, V in, const V* skip, const std::string& alpha);
//   Result<V> head(const FredsnetHead& h, const V* const* inputs, int n);
//   Status finish(V logits, V depth);
template <typename Net>
Status walk_fredsnet(const FredsnetConfig& cfg, Net& net) {
  using V = typename Net::Value;
  PANONAV_ASSIGN_OR_RETURN(V t, net.input());
  const std::string bb = "feature_extractor.encoder.";
  PANONAV_ASSIGN_OR_RETURN(t, net.stem(bb, t));
  const std::array<int, 4>& blocks = fredsnet_stage_blocks(cfg.backbone);
  std::array<V, 4> feats{};
  for (int s = 0; s < 4; ++s) {
    for (int b = 0; b < blocks[static_cast<std::size_t>(s)]; ++b) {
      const std::string name = bb + "layer" + std::to_string(s + 1) + "." + std::to_string(b);
      const int stride = (s > 0 && b == 0) ? 2 : 1;
      PANONAV_ASSIGN_OR_RETURN(
          t, net.resnet_block(name, t, cfg.stage_planes[static_cast<std::size_t>(s)], stride));
    }
    feats[static_cast<std::size_t>(s)] = t;
  }

  // Encoder: f_i = FB_i(convB_{i-1}(down(f_{i-1})) + feature_i).
  std::array<V, 4> f{};
  PANONAV_ASSIGN_OR_RETURN(f[0], net.fourier_block("Encoder.FB1", feats[0]));
  for (int i = 1; i < 4; ++i) {
    const std::string n = std::to_string(i);
    const auto si = static_cast<std::size_t>(i);
    PANONAV_ASSIGN_OR_RETURN(V dn, net.down("Encoder.down" + n, f[si - 1]));
    PANONAV_ASSIGN_OR_RETURN(V c, net.wconv("Encoder.convB" + n, dn, cfg.feature_width(i),
                                            FredsnetAct::kPrelu, &feats[si], ""));
    PANONAV_ASSIGN_OR_RETURN(f[si], net.fourier_block("Encoder.FB" + std::to_string(i + 1), c));
  }
  PANONAV_ASSIGN_OR_RETURN(
      V z, net.wconv("Encoder.convB4", f[3], cfg.latent, FredsnetAct::kPrelu, nullptr, ""));

  // Decoder: d_k = FB_k(up(convB_k(d_prev)) + alpha_k * f_k), d1 at 1/32 without the upsample.
  std::array<V, 6> d{};
  {
    PANONAV_ASSIGN_OR_RETURN(V c, net.wconv("Decoder.convB4", z, cfg.feature_width(3),
                                            FredsnetAct::kPrelu, &f[3], "Decoder.alpha4"));
    PANONAV_ASSIGN_OR_RETURN(d[0], net.fourier_block("Decoder.FB4", c));
  }
  for (int k = 3; k >= 1; --k) {
    const std::string n = std::to_string(k);
    const auto sk = static_cast<std::size_t>(k);
    PANONAV_ASSIGN_OR_RETURN(V c,
                             net.wconv("Decoder.convB" + n, d[3 - sk], cfg.feature_width(k - 1),
                                       FredsnetAct::kPrelu, nullptr, ""));
    PANONAV_ASSIGN_OR_RETURN(V u, net.up("Decoder.up" + n, c, &f[sk - 1], "Decoder.alpha" + n));
    PANONAV_ASSIGN_OR_RETURN(d[4 - sk], net.fourier_block("Decoder.FB" + n, u));
  }
  for (int u = 1; u <= 2; ++u) {
    const std::string p = "Decoder.U" + std::to_string(u);
    const auto su = static_cast<std::size_t>(u);
    PANONAV_ASSIGN_OR_RETURN(V c, net.wconv(p + ".0", d[2 + su], cfg.decoder_tail[su - 1],
                                            FredsnetAct::kPrelu, nullptr, ""));
    PANONAV_ASSIGN_OR_RETURN(V up, net.up(p + ".up", c, nullptr, ""));
    PANONAV_ASSIGN_OR_RETURN(d[3 + su], net.fourier_block(p + ".2", up));
  }

  // Heads: the semantic one reads d2..d6, the depth one d4..d6.
  const FredsnetHead sem{
      "SemanticSegmentator", ".outSemanticConv", FredsnetAct::kRelu, cfg.num_classes, true, false};
  const V* sem_in[5] = {&d[1], &d[2], &d[3], &d[4], &d[5]};
  PANONAV_ASSIGN_OR_RETURN(V logits, net.head(sem, sem_in, 5));
  const FredsnetHead dep{"DepthEstimator", ".outDepthConv", FredsnetAct::kPrelu, 1, false, true};
  const V* dep_in[3] = {&d[3], &d[4], &d[5]};
  PANONAV_ASSIGN_OR_RETURN(V depth, net.head(dep, dep_in, 3));
  return net.finish(logits, depth);
}

}  // namespace panonav
