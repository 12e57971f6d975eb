// SPDX-License-Identifier: Apache-2.0
// The fp32 engine against the PyTorch reference model (tools/fredsnet) on random-initialised
// models with randomised BN statistics, PReLU slopes and alphas (tests/fixtures/parity, made
// by tools/make_parity_fixture.py). Also: identical bits for any thread count, zero heap
// allocations in run() after the first call, and a caller-provided arena.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "base/aligned_buffer.hpp"
#include "common/alloc_counter.hpp"
#include "common/npy.hpp"
#include "panonav/engine.hpp"
#include "panonav/model.hpp"

namespace panonav {
namespace {

using testing::read_npy;

std::string fixture_dir(const std::string& name) {
  if (const char* d = std::getenv("PANONAV_PARITY_DIR")) return std::string(d) + "/" + name;
  return std::string(PANONAV_FIXTURE_DIR) + "/parity/" + name;
}

struct Reference {
  Model model;
  testing::NpyArray<float> input, depth, logits;
  testing::NpyArray<std::uint8_t> labels;
};

Reference load_reference(const std::string& name) {
  const std::string dir = fixture_dir(name);
  auto model = Model::load(dir + "/model.safetensors");
  EXPECT_TRUE(model.is_ok()) << model.status().to_string();
  auto input = read_npy<float>(dir + "/input.npy");
  auto depth = read_npy<float>(dir + "/depth.npy");
  auto logits = read_npy<float>(dir + "/logits.npy");
  auto labels = read_npy<std::uint8_t>(dir + "/labels.npy");
  EXPECT_TRUE(input.is_ok() && depth.is_ok() && logits.is_ok() && labels.is_ok())
      << "fixture " << dir << " is incomplete";
  return Reference{std::move(model).value(), std::move(input).value(), std::move(depth).value(),
                   std::move(logits).value(), std::move(labels).value()};
}

float range_of(const std::vector<float>& v) {
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  return *hi - *lo;
}

class Parity : public ::testing::TestWithParam<std::string> {};

TEST_P(Parity, MatchesPyTorchReference) {
  Reference ref = load_reference(GetParam());
  const FredsnetConfig& cfg = ref.model.config();
  const int H = cfg.input_h, W = cfg.input_w, C = cfg.num_classes;
  ASSERT_EQ(ref.input.size(), static_cast<std::size_t>(H) * W * 3);

  EngineOptions opt;
  opt.threads = 2;
  auto engine = Engine::create(ref.model, opt);
  ASSERT_TRUE(engine.is_ok()) << engine.status().to_string();
  InferenceOutputs out;
  ASSERT_TRUE(engine->run(ref.input.data.data(), 0, &out).is_ok());
  ASSERT_EQ(out.height, H);
  ASSERT_EQ(out.width, W);
  ASSERT_EQ(out.classes, C);

  const float depth_range = range_of(ref.depth.data);
  ASSERT_GT(depth_range, 0.0f) << "fixture depth is constant: the test would prove nothing";
  float depth_err = 0.0f;
  for (std::size_t i = 0; i < ref.depth.size(); ++i) {
    depth_err = std::max(depth_err, std::fabs(out.depth[i] - ref.depth.data[i]));
  }
  EXPECT_LE(depth_err, 1e-4f * depth_range) << "depth range " << depth_range;

  const float logit_range = range_of(ref.logits.data);
  ASSERT_GT(logit_range, 0.0f);
  float logit_err = 0.0f;
  for (int c = 0; c < C; ++c) {
    for (int p = 0; p < H * W; ++p) {
      const float want = ref.logits.data[static_cast<std::size_t>(c) * H * W + p];
      const float got = out.logits[static_cast<std::size_t>(p) * C + c];
      logit_err = std::max(logit_err, std::fabs(got - want));
    }
  }
  EXPECT_LE(logit_err, 1e-4f * logit_range) << "logit range " << logit_range;

  std::size_t agree = 0;
  for (int p = 0; p < H * W; ++p) agree += out.labels[p] == ref.labels.data[p];
  EXPECT_GE(static_cast<double>(agree) / (H * W), 0.999);
  std::printf(
      "[ %s ] depth max err %.3g (range %.3g), logits max err %.3g (range %.3g), "
      "labels %.4f%% agree\n",
      GetParam().c_str(), depth_err, depth_range, logit_err, logit_range, 100.0 * agree / (H * W));
}

TEST_P(Parity, SameBitsForAnyThreadCountAndNoAllocationsPerFrame) {
  Reference ref = load_reference(GetParam());
  const FredsnetConfig& cfg = ref.model.config();
  const std::size_t n = static_cast<std::size_t>(cfg.input_h) * cfg.input_w;
  std::vector<float> depth1, logits1;
  for (int threads : {1, 2, 3}) {
    EngineOptions opt;
    opt.threads = threads;
    auto engine = Engine::create(ref.model, opt);
    ASSERT_TRUE(engine.is_ok()) << engine.status().to_string();
    InferenceOutputs out;
    ASSERT_TRUE(engine->run(ref.input.data.data(), 0, &out).is_ok());
    const std::uint64_t before = testing::allocation_count();
    ASSERT_TRUE(engine->run(ref.input.data.data(), 0, &out).is_ok());
    ASSERT_TRUE(engine->run(ref.input.data.data(), 0, &out).is_ok());
    EXPECT_EQ(testing::allocation_count() - before, 0u) << threads << " threads";
    std::vector<float> depth(out.depth, out.depth + n);
    std::vector<float> logits(out.logits, out.logits + n * cfg.num_classes);
    if (threads == 1) {
      depth1 = depth;
      logits1 = logits;
    } else {
      EXPECT_EQ(0, std::memcmp(depth.data(), depth1.data(), n * sizeof(float)))
          << threads << " threads";
      EXPECT_EQ(0, std::memcmp(logits.data(), logits1.data(), logits.size() * sizeof(float)))
          << threads << " threads";
    }
  }
}

TEST_P(Parity, CallerProvidedArena) {
  Reference ref = load_reference(GetParam());
  auto plan = Engine::plan(ref.model.config(), {});
  ASSERT_TRUE(plan.is_ok());
  EXPECT_GE(plan->memory.arena_bytes, plan->memory.arena_lower_bound_bytes);
  EXPECT_LE(static_cast<double>(plan->memory.arena_bytes),
            1.1 * static_cast<double>(plan->memory.arena_lower_bound_bytes));

  AlignedBuffer small(plan->memory.arena_bytes - 64);
  auto refused = Engine::create(ref.model, {}, small.span());
  ASSERT_FALSE(refused.is_ok());
  EXPECT_EQ(refused.status().code(), StatusCode::kResourceExhausted);
  // The message names the model and both sizes.
  EXPECT_NE(
      refused.status().message().find(ref.model.source_name() + ": the caller's arena of " +
                                      std::to_string(small.size()) + " bytes is smaller than the " +
                                      std::to_string(plan->memory.arena_bytes)),
      std::string::npos)
      << refused.status().message();

  auto needed = Engine::arena_bytes(ref.model, {});
  ASSERT_TRUE(needed.is_ok());
  EXPECT_EQ(*needed, plan->memory.arena_bytes);
  AlignedBuffer arena(*needed);
  auto engine = Engine::create(ref.model, {}, arena.span());
  ASSERT_TRUE(engine.is_ok()) << engine.status().to_string();
  EXPECT_EQ(engine->arena_bytes(), *needed);
  InferenceOutputs out;
  ASSERT_TRUE(engine->run(ref.input.data.data(), 0, &out).is_ok());
  const auto* base = reinterpret_cast<const std::byte*>(out.depth);
  EXPECT_GE(base, arena.data());
  EXPECT_LT(base, arena.data() + arena.size());
}

// PANONAV_PARITY_FIXTURES=published (with PANONAV_PARITY_DIR) runs the long test on the
// published configuration; see tests/nn/run_long_parity.sh.
std::vector<std::string> fixture_names() {
  std::string list = "tiny18,tiny34,tiny50";
  if (const char* env = std::getenv("PANONAV_PARITY_FIXTURES")) list = env;
  std::vector<std::string> names;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    if (comma > start) names.push_back(list.substr(start, comma - start));
    start = comma + 1;
  }
  return names;
}

INSTANTIATE_TEST_SUITE_P(Fixtures, Parity, ::testing::ValuesIn(fixture_names()));

}  // namespace
}  // namespace panonav
