// SPDX-License-Identifier: Apache-2.0
// Shape-only plans of whole configurations: the graph's convolution MACs against the figure
// docs/FREDSNET.md gives for the published model, and the arena against its lower bound.
#include <gtest/gtest.h>

#include "panonav/engine.hpp"

namespace panonav {
namespace {

TEST(EnginePlan, PublishedModelHas50Point25GigaMacs) {
  FredsnetConfig published;  // the defaults are the published ResNet-50 configuration
  auto plan = Engine::plan(published, {});
  ASSERT_TRUE(plan.is_ok()) << plan.status().to_string();
  // docs/FREDSNET.md: 50.25 G multiply-accumulates in convolutions per 512x256 frame.
  EXPECT_NEAR(static_cast<double>(plan->macs_per_frame) * 1e-9, 50.25, 0.005);
  EXPECT_LE(static_cast<double>(plan->memory.arena_bytes),
            1.1 * static_cast<double>(plan->memory.arena_lower_bound_bytes));
}

TEST(EnginePlan, LightConfigurationsMatchTargetsTable) {
  // docs/TARGETS.md: ResNet-18 backbone, FourierBlocks at its widths, latent 256, decoder tail
  // 32/16, heads 64: 8.82 GMAC; with tail 16/16 and heads 32: 7.94 GMAC.
  FredsnetConfig c;
  c.backbone = Backbone::kResNet18;
  c.latent = 256;
  c.decoder_tail = {32, 16};
  c.head_width = 64;
  auto a = Engine::plan(c, {});
  ASSERT_TRUE(a.is_ok()) << a.status().to_string();
  EXPECT_NEAR(static_cast<double>(a->macs_per_frame) * 1e-9, 8.82, 0.01);
  c.decoder_tail = {16, 16};
  c.head_width = 32;
  auto b = Engine::plan(c, {});
  ASSERT_TRUE(b.is_ok());
  EXPECT_NEAR(static_cast<double>(b->macs_per_frame) * 1e-9, 7.94, 0.01);
}

}  // namespace
}  // namespace panonav
