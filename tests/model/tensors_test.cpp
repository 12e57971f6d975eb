// SPDX-License-Identifier: Apache-2.0
// expected_tensors against figures worked out here from the architecture, not from the code
// under test: per-block parameter arithmetic, hand-derived names and shapes, and the
// published checkpoint's own figures in docs/FREDSNET.md (1178 entries, 115.94 M).
#include <gtest/gtest.h>

#include <cstdint>
#include <set>
#include <string>

#include "model/safetensors_builder.hpp"
#include "panonav/model.hpp"

namespace panonav {
namespace {

using i64 = std::int64_t;

// Element counts of each building block of MODEL_FORMAT.md, as closed forms.
i64 bn(i64 n) {
  return 4 * n;
}
i64 circ(i64 in, i64 out, i64 k, bool with_bn, bool prelu) {
  return out * in * k * k + out + (with_bn ? bn(out) : 0) + (prelu ? out : 0);
}
i64 wconv(i64 in, i64 out, bool prelu) {
  const i64 q = in / 4;
  return circ(in, q, 1, true, prelu) + circ(q, q, 3, true, prelu) + circ(q, out, 1, true, prelu);
}
i64 spectra(i64 c) {
  const i64 m = c / 2;
  return (m * c + m + bn(m) + m) + (m * m + m + bn(m) + m) + (c * m + c);
}
i64 fourier_block(i64 c) {
  const i64 h = c / 2;
  return 3 * (h * h * 9 + h) + spectra(h) + 2 * (bn(h) + h);
}

// Tensor counts per block: BN 4, CircConv 2 (+4 bn, +1 prelu), WConv 3 CircConvs,
// Spectra 16, FourierBlock 6 + 16 + 10.
constexpr i64 kWconvPreluTensors = 3 * 7;
constexpr i64 kWconvReluTensors = 3 * 6;
constexpr i64 kFourierBlockTensors = 32;

struct Figures {
  i64 tensors = 0;
  i64 elements = 0;
};

Figures backbone_figures(const FredsnetConfig& c) {
  const bool r50 = c.backbone == Backbone::kResNet50;
  const int blocks[4] = {
      c.backbone == Backbone::kResNet18 ? 2 : 3, c.backbone == Backbone::kResNet18 ? 2 : 4,
      c.backbone == Backbone::kResNet18 ? 2 : 6, c.backbone == Backbone::kResNet18 ? 2 : 3};
  Figures f{5, c.stem_width * 3 * 49 + bn(c.stem_width)};
  i64 in = c.stem_width;
  for (int s = 0; s < 4; ++s) {
    const i64 p = c.stage_planes[static_cast<std::size_t>(s)];
    const i64 out = r50 ? 4 * p : p;
    for (int b = 0; b < blocks[s]; ++b) {
      const i64 block_in = b == 0 ? in : out;
      if (r50) {
        f.tensors += 15;
        f.elements += p * block_in + bn(p) + p * p * 9 + bn(p) + out * p + bn(out);
      } else {
        f.tensors += 10;
        f.elements += p * block_in * 9 + bn(p) + p * p * 9 + bn(p);
      }
      if (b == 0 && (s > 0 || in != out)) {
        f.tensors += 5;
        f.elements += out * in + bn(out);
      }
    }
    in = out;
  }
  return f;
}

Figures network_figures(const FredsnetConfig& c) {
  Figures f = backbone_figures(c);
  const i64 e = c.backbone == Backbone::kResNet50 ? 4 : 1;
  const i64 w[4] = {c.stage_planes[0] * e, c.stage_planes[1] * e, c.stage_planes[2] * e,
                    c.stage_planes[3] * e};
  const i64 d5 = c.decoder_tail[0], d6 = c.decoder_tail[1], head = c.head_width;
  // Encoder: four blocks and four links.
  f.tensors += 4 * kFourierBlockTensors + 4 * kWconvPreluTensors;
  for (int i = 0; i < 4; ++i) f.elements += fourier_block(w[i]);
  f.elements += wconv(w[0], w[1], true) + wconv(w[1], w[2], true) + wconv(w[2], w[3], true) +
                wconv(w[3], c.latent, true);
  // Decoder: four links with a scalar each, four blocks, then the two upsampling stages.
  f.tensors += 6 * kWconvPreluTensors + 4 + 6 * kFourierBlockTensors;
  f.elements += wconv(c.latent, w[3], true) + wconv(w[3], w[2], true) + wconv(w[2], w[1], true) +
                wconv(w[1], w[0], true) + 4;
  for (int i = 0; i < 4; ++i) f.elements += fourier_block(w[i]);
  f.elements += wconv(w[0], d5, true) + fourier_block(d5) + wconv(d5, d6, true) + fourier_block(d6);
  // Semantic head: mediators from d2..d6, alphas 1..4, the output conv with bn.
  f.tensors += 5 * kWconvReluTensors + 4 + 6;
  for (i64 in : {w[2], w[1], w[0], d5, d6}) f.elements += wconv(in, head, false);
  f.elements += 4 + circ(head, c.num_classes, 3, true, false);
  // Depth head: mediators from d4..d6, alphas 1..2, the output conv without bn.
  f.tensors += 3 * kWconvPreluTensors + 2 + 2;
  for (i64 in : {w[0], d5, d6}) f.elements += wconv(in, head, true);
  f.elements += 2 + circ(head, 1, 3, false, false);
  return f;
}

Figures figures_of(const std::vector<TensorSpec>& specs) {
  Figures f{static_cast<i64>(specs.size()), 0};
  for (const TensorSpec& s : specs) {
    i64 n = 1;
    for (i64 d : s.shape) n *= d;
    f.elements += n;
  }
  return f;
}

FredsnetConfig published() {
  FredsnetConfig c;  // the defaults are the published widths
  c.class_names = testing::class_names(14);
  return c;
}

TEST(ExpectedTensors, PublishedModelFigures) {
  const std::vector<TensorSpec> specs = expected_tensors(published());
  const Figures got = figures_of(specs);
  const Figures want = network_figures(published());
  EXPECT_EQ(want.tensors, 966);
  EXPECT_EQ(want.elements, 116045497);
  EXPECT_EQ(got.tensors, want.tensors);
  EXPECT_EQ(got.elements, want.elements);
}

// From the stored set back to the authors' checkpoint by adding what converters drop
// (MODEL_FORMAT.md): this ties our list to the checkpoint's own figures (docs/FREDSNET.md).
TEST(ExpectedTensors, PublishedModelMatchesTheCheckpointFigures) {
  const std::vector<TensorSpec> specs = expected_tensors(published());
  i64 batch_norms = 0, running_stats = 0;
  for (const TensorSpec& s : specs) {
    const bool var = s.name.ends_with(".running_var");
    if (var || s.name.ends_with(".running_mean")) running_stats += s.shape.at(0);
    if (var) ++batch_norms;
  }
  // Backbone 1 + 16 blocks * 3 + 4 downsamples; 18 WConvs * 3; 10 FourierBlocks * 4; 1 head.
  EXPECT_EQ(batch_norms, 53 + 54 + 40 + 1);

  const i64 fourier_blocks = 10;
  const i64 unused_depth_bn = 4;                   // outDepthConv owns a BN it never applies
  const i64 unused_prelus = 5 * 3 + 1 + 1;         // relu CircConvs: 5 mediators * 3 + 2 outputs
  const i64 duplicate_names = 4 * fourier_blocks;  // AF1/AF2 (FastFC), inConv.2/midConv.2
  const i64 alphas0 = 2;
  const i64 num_batches_tracked = batch_norms + 1;
  EXPECT_EQ(static_cast<i64>(specs.size()) + num_batches_tracked + unused_depth_bn + unused_prelus +
                duplicate_names + alphas0,
            1178);

  // Learnable parameters (shared modules counted once, buffers not at all): ours, less the
  // running statistics, plus the unused learnables (depth BN weight and bias, the prelus,
  // both alphas.0).
  const i64 head = 128;
  i64 unused_prelu_params = 14 + 1;
  for (i64 in : {1024, 512, 256, 64, 16}) unused_prelu_params += 2 * (in / 4) + head;
  const i64 learnable = figures_of(specs).elements - running_stats + 2 + unused_prelu_params + 2;
  EXPECT_EQ(learnable, 115940584);
  EXPECT_EQ((learnable + 5000) / 10000, 11594);  // "115.94 M parameters"
}

TEST(ExpectedTensors, TinyVariantFigures) {
  const std::pair<Backbone, i64> cases[] = {
      {Backbone::kResNet18, 801}, {Backbone::kResNet34, 881}, {Backbone::kResNet50, 966}};
  for (const auto& [bb, count] : cases) {
    const FredsnetConfig c = testing::tiny_config(bb);
    const Figures got = figures_of(expected_tensors(c));
    const Figures want = network_figures(c);
    EXPECT_EQ(want.tensors, count);
    EXPECT_EQ(got.tensors, want.tensors);
    EXPECT_EQ(got.elements, want.elements);
  }
}

TEST(ExpectedTensors, NamesAreUniqueAndNothingDroppedSurvives) {
  for (Backbone bb : {Backbone::kResNet18, Backbone::kResNet34, Backbone::kResNet50}) {
    std::set<std::string> names;
    for (const TensorSpec& s : expected_tensors(testing::tiny_config(bb))) {
      EXPECT_TRUE(names.insert(s.name).second) << "duplicate " << s.name;
      EXPECT_FALSE(s.name.ends_with("num_batches_tracked")) << s.name;
      EXPECT_EQ(s.name.find(".inConv.2."), std::string::npos) << s.name;
      EXPECT_EQ(s.name.find(".midConv.2."), std::string::npos) << s.name;
      EXPECT_FALSE(s.name.ends_with("block.0.AF1.weight")) << s.name;
      EXPECT_FALSE(s.name.ends_with("block.0.AF2.weight")) << s.name;
      EXPECT_EQ(s.name.find("alphas.0"), std::string::npos) << s.name;
    }
  }
}

const TensorSpec* find(const std::vector<TensorSpec>& specs, const std::string& name) {
  for (const TensorSpec& s : specs) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

void expect_shape(const std::vector<TensorSpec>& specs, const std::string& name,
                  std::vector<i64> shape) {
  const TensorSpec* s = find(specs, name);
  ASSERT_NE(s, nullptr) << "missing " << name;
  EXPECT_EQ(s->shape, shape) << name;
}

// Tiny ResNet-18: f = 8,16,32,64; latent 32; d5, d6 = 16, 8; head 16; 14 classes.
TEST(ExpectedTensors, TinyResNet18NamesAndShapes) {
  const std::vector<TensorSpec> s = expected_tensors(testing::tiny_config());
  const std::string bb = "feature_extractor.encoder.";
  expect_shape(s, bb + "conv1.weight", {8, 3, 7, 7});
  expect_shape(s, bb + "bn1.running_var", {8});
  expect_shape(s, bb + "layer1.0.conv1.weight", {8, 8, 3, 3});
  EXPECT_EQ(find(s, bb + "layer1.0.downsample.0.weight"), nullptr);  // stride 1, 8 -> 8
  EXPECT_EQ(find(s, bb + "layer1.0.conv3.weight"), nullptr);         // basic block
  expect_shape(s, bb + "layer2.0.conv1.weight", {16, 8, 3, 3});
  expect_shape(s, bb + "layer2.0.downsample.0.weight", {16, 8, 1, 1});
  expect_shape(s, bb + "layer2.0.downsample.1.bias", {16});
  expect_shape(s, bb + "layer2.1.conv1.weight", {16, 16, 3, 3});
  EXPECT_EQ(find(s, bb + "layer2.1.downsample.0.weight"), nullptr);
  EXPECT_EQ(find(s, bb + "layer2.2.conv1.weight"), nullptr);  // two blocks per stage
  expect_shape(s, bb + "layer4.1.bn2.weight", {64});

  const std::string fb1 = "Encoder.FB1.block.0.";
  expect_shape(s, fb1 + "conv_ll.weight", {4, 4, 3, 3});
  expect_shape(s, fb1 + "conv_lg.bias", {4});
  expect_shape(s, fb1 + "conv_gg.inConv.0.weight", {2, 4, 1, 1});
  expect_shape(s, fb1 + "conv_gg.inConv.1.running_mean", {2});
  expect_shape(s, fb1 + "conv_gg.AF1.weight", {2});
  expect_shape(s, fb1 + "conv_gg.midConv.0.weight", {2, 2, 1, 1});
  expect_shape(s, fb1 + "conv_gg.AF2.weight", {2});
  expect_shape(s, fb1 + "conv_gg.outConv.weight", {4, 2, 1, 1});
  expect_shape(s, fb1 + "conv_gg.outConv.bias", {4});
  expect_shape(s, fb1 + "bnaf1.0.weight", {4});
  expect_shape(s, fb1 + "bnaf1.1.weight", {4});
  expect_shape(s, fb1 + "bnaf2.1.weight", {4});
  expect_shape(s, "Encoder.FB4.block.0.conv_gg.midConv.0.weight", {16, 16, 1, 1});
  expect_shape(s, "Encoder.convB1.layer1.0.Conv.weight", {2, 8, 1, 1});
  expect_shape(s, "Encoder.convB1.layer1.4.Conv.weight", {16, 2, 1, 1});
  expect_shape(s, "Encoder.convB4.layer1.2.Conv.weight", {16, 16, 3, 3});
  expect_shape(s, "Encoder.convB4.layer1.2.prelu.weight", {16});
  expect_shape(s, "Encoder.convB4.layer1.4.Conv.weight", {32, 16, 1, 1});

  expect_shape(s, "Decoder.convB4.layer1.0.Conv.weight", {8, 32, 1, 1});
  expect_shape(s, "Decoder.convB4.layer1.4.bn.running_var", {64});
  expect_shape(s, "Decoder.alpha4", {1});
  expect_shape(s, "Decoder.alpha1", {1});
  expect_shape(s, "Decoder.convB1.layer1.4.Conv.weight", {8, 4, 1, 1});
  expect_shape(s, "Decoder.FB1.block.0.conv_gl.weight", {4, 4, 3, 3});
  expect_shape(s, "Decoder.U1.0.layer1.4.Conv.weight", {16, 2, 1, 1});
  expect_shape(s, "Decoder.U1.2.block.0.conv_ll.weight", {8, 8, 3, 3});
  expect_shape(s, "Decoder.U2.0.layer1.4.Conv.weight", {8, 4, 1, 1});
  expect_shape(s, "Decoder.U2.2.block.0.bnaf2.1.weight", {4});

  const std::string sem = "SemanticSegmentator.";
  expect_shape(s, sem + "ScaleMediator.0.0.layer1.0.Conv.weight", {8, 32, 1, 1});
  expect_shape(s, sem + "ScaleMediator.4.0.layer1.4.Conv.weight", {16, 2, 1, 1});
  expect_shape(s, sem + "ScaleMediator.4.0.layer1.4.bn.weight", {16});
  EXPECT_EQ(find(s, sem + "ScaleMediator.0.0.layer1.0.prelu.weight"), nullptr);  // relu
  expect_shape(s, sem + "alphas.1", {1});
  expect_shape(s, sem + "alphas.4", {1});
  expect_shape(s, sem + "outSemanticConv.Conv.weight", {14, 16, 3, 3});
  expect_shape(s, sem + "outSemanticConv.bn.running_var", {14});
  EXPECT_EQ(find(s, sem + "outSemanticConv.prelu.weight"), nullptr);

  const std::string dep = "DepthEstimator.";
  expect_shape(s, dep + "ScaleMediator.0.0.layer1.0.Conv.weight", {2, 8, 1, 1});
  expect_shape(s, dep + "ScaleMediator.2.0.layer1.2.prelu.weight", {2});
  expect_shape(s, dep + "alphas.2", {1});
  EXPECT_EQ(find(s, dep + "ScaleMediator.3.0.layer1.0.Conv.weight"), nullptr);
  EXPECT_EQ(find(s, dep + "alphas.3"), nullptr);
  expect_shape(s, dep + "outDepthConv.Conv.weight", {1, 16, 3, 3});
  expect_shape(s, dep + "outDepthConv.Conv.bias", {1});
  EXPECT_EQ(find(s, dep + "outDepthConv.bn.weight"), nullptr);
  EXPECT_EQ(find(s, dep + "outDepthConv.prelu.weight"), nullptr);

  // Forward order: backbone first, depth output last, encoder before decoder before heads.
  EXPECT_EQ(s.front().name, bb + "conv1.weight");
  EXPECT_EQ(s.back().name, dep + "outDepthConv.Conv.bias");
  auto pos = [&](const std::string& n) { return find(s, n) - s.data(); };
  EXPECT_LT(pos(bb + "layer4.1.bn2.running_var"), pos(fb1 + "conv_ll.weight"));
  EXPECT_LT(pos("Encoder.convB4.layer1.4.prelu.weight"),
            pos("Decoder.convB4.layer1.0.Conv.weight"));
  EXPECT_LT(pos("Decoder.U2.2.block.0.bnaf2.1.weight"),
            pos(sem + "ScaleMediator.0.0.layer1.0.Conv.weight"));
  EXPECT_LT(pos(sem + "outSemanticConv.bn.running_var"),
            pos(dep + "ScaleMediator.0.0.layer1.0.Conv.weight"));
}

TEST(ExpectedTensors, PublishedBottleneckShapes) {
  const std::vector<TensorSpec> s = expected_tensors(published());
  const std::string bb = "feature_extractor.encoder.";
  expect_shape(s, bb + "conv1.weight", {64, 3, 7, 7});
  expect_shape(s, bb + "layer1.0.conv1.weight", {64, 64, 1, 1});
  expect_shape(s, bb + "layer1.0.downsample.0.weight", {256, 64, 1, 1});  // 64 -> 256
  expect_shape(s, bb + "layer1.1.conv1.weight", {64, 256, 1, 1});
  expect_shape(s, bb + "layer2.0.conv2.weight", {128, 128, 3, 3});
  expect_shape(s, bb + "layer2.3.conv3.weight", {512, 128, 1, 1});
  expect_shape(s, bb + "layer3.5.conv3.weight", {1024, 256, 1, 1});
  expect_shape(s, bb + "layer4.0.downsample.0.weight", {2048, 1024, 1, 1});
  expect_shape(s, bb + "layer4.2.bn3.running_mean", {2048});
  EXPECT_EQ(find(s, bb + "layer4.3.conv1.weight"), nullptr);
  EXPECT_EQ(find(s, bb + "layer3.1.downsample.0.weight"), nullptr);
  EXPECT_EQ(find(s, bb + "fc.weight"), nullptr);
  expect_shape(s, "Encoder.FB4.block.0.conv_ll.weight", {1024, 1024, 3, 3});
  expect_shape(s, "Encoder.FB4.block.0.conv_gg.outConv.weight", {1024, 512, 1, 1});
  expect_shape(s, "Encoder.convB4.layer1.4.Conv.weight", {1024, 512, 1, 1});
  expect_shape(s, "Decoder.convB4.layer1.0.Conv.weight", {256, 1024, 1, 1});
  expect_shape(s, "Decoder.U1.0.layer1.4.Conv.weight", {64, 64, 1, 1});
  expect_shape(s, "Decoder.U2.0.layer1.4.Conv.weight", {16, 16, 1, 1});
  expect_shape(s, "SemanticSegmentator.ScaleMediator.0.0.layer1.0.Conv.weight", {256, 1024, 1, 1});
  expect_shape(s, "SemanticSegmentator.outSemanticConv.Conv.weight", {14, 128, 3, 3});
  expect_shape(s, "DepthEstimator.ScaleMediator.0.0.layer1.0.Conv.weight", {64, 256, 1, 1});
}

}  // namespace
}  // namespace panonav
