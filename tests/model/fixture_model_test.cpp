// SPDX-License-Identifier: Apache-2.0
// The model files that the Python reference (tools/fredsnet) exported for the parity tests:
// written by other code from the same format document, so they check that both sides agree
// on every name, shape and byte offset. The configurations and the weight distributions are
// those stated in tests/fixtures/parity/README.md.
#include <gtest/gtest.h>

#include <cstring>
#include <ostream>
#include <string>

#include "panonav/model.hpp"

namespace panonav {
namespace {

struct Fixture {
  const char* dir;
  Backbone backbone;
  std::array<int, 4> planes;
  int latent;
  std::array<int, 2> tail;
  int head;
  int classes;
  int h, w;
  std::size_t tensors;  // from the architecture arithmetic of tensors_test.cpp
};

void PrintTo(const Fixture& f, std::ostream* os) {
  *os << f.dir;
}

class ParityFixture : public ::testing::TestWithParam<Fixture> {};

// Every value of `t` lies in [lo, hi].
void expect_values_in(const TensorInfo& t, float lo, float hi) {
  for (std::size_t i = 0; i < t.data.size() / 4; ++i) {
    float f;
    std::memcpy(&f, t.data.data() + 4 * i, 4);
    ASSERT_TRUE(f >= lo && f <= hi) << t.name << "[" << i << "] = " << f;
  }
}

bool ends_with(const std::string& s, const char* suffix) {
  return s.ends_with(suffix);
}

TEST_P(ParityFixture, LoadsWithTheDocumentedConfiguration) {
  const Fixture& fx = GetParam();
  const std::string path =
      std::string(PANONAV_FIXTURE_DIR) + "/parity/" + fx.dir + "/model.safetensors";
  Result<Model> r = Model::load(path);
  ASSERT_TRUE(r.is_ok()) << r.status().to_string();
  const FredsnetConfig& c = r->config();
  EXPECT_EQ(c.backbone, fx.backbone);
  EXPECT_EQ(c.stem_width, 8);
  EXPECT_EQ(c.stage_planes, fx.planes);
  EXPECT_EQ(c.latent, fx.latent);
  EXPECT_EQ(c.decoder_tail, fx.tail);
  EXPECT_EQ(c.head_width, fx.head);
  EXPECT_EQ(c.num_classes, fx.classes);
  EXPECT_EQ(c.input_h, fx.h);
  EXPECT_EQ(c.input_w, fx.w);
  EXPECT_EQ(c.mean, (std::array<float, 3>{0.485f, 0.456f, 0.406f}));
  EXPECT_EQ(r->tensors().size(), fx.tensors);

  // Reading the documented distributions through our spans shows that each span covers its
  // own tensor's bytes: a shifted offset would read convolution weights or a neighbour.
  int running_vars = 0, slopes = 0, alphas = 0;
  for (const TensorInfo& t : r->tensors()) {
    const std::string& n = t.name;
    if (ends_with(n, ".running_var")) {
      expect_values_in(t, 0.5f, 1.5f);
      ++running_vars;
    } else if (ends_with(n, ".prelu.weight") || ends_with(n, ".AF1.weight") ||
               ends_with(n, ".AF2.weight") || ends_with(n, ".bnaf1.1.weight") ||
               ends_with(n, ".bnaf2.1.weight")) {
      expect_values_in(t, 0.05f, 0.5f);
      ++slopes;
    } else if (n.find(".alpha") != std::string::npos) {
      ASSERT_EQ(t.shape, (std::vector<std::int64_t>{1}));
      expect_values_in(t, 0.5f, 1.5f);
      ++alphas;
    }
  }
  EXPECT_GT(running_vars, 100);
  EXPECT_GT(slopes, 50);
  EXPECT_EQ(alphas, 4 + 4 + 2);
}

INSTANTIATE_TEST_SUITE_P(
    Parity, ParityFixture,
    ::testing::Values(
        Fixture{"tiny18", Backbone::kResNet18, {8, 16, 32, 64}, 32, {16, 8}, 16, 14, 64, 128, 801},
        // Stem 8 into 4 planes: layer1 needs a downsample here, so 5 more than 881.
        Fixture{"tiny34", Backbone::kResNet34, {4, 8, 16, 32}, 16, {8, 8}, 8, 14, 96, 192, 886},
        Fixture{"tiny50", Backbone::kResNet50, {4, 8, 8, 16}, 32, {16, 8}, 16, 5, 32, 64, 966}),
    [](const ::testing::TestParamInfo<Fixture>& p) { return std::string(p.param.dir); });

}  // namespace
}  // namespace panonav
