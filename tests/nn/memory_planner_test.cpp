// SPDX-License-Identifier: Apache-2.0
#include "nn/memory_planner.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "base/aligned_buffer.hpp"

namespace panonav::nn {
namespace {

TEST(MemoryPlanner, DisjointLifetimesShareOneSlot) {
  std::vector<PlannedBuffer> b = {{1000, 0, 1}, {1000, 2, 3}, {1000, 4, 5}};
  const MemoryPlan p = plan_memory(b);
  EXPECT_EQ(p.arena_bytes, align_up(1000));
  EXPECT_EQ(p.lower_bound_bytes, align_up(1000));
  EXPECT_FALSE(plan_has_overlap(b));
}

TEST(MemoryPlanner, OverlappingLifetimesGetDisjointBytes) {
  // A chain where each buffer lives across two ops: every neighbour pair is alive together.
  std::vector<PlannedBuffer> b = {{640, 0, 1}, {128, 1, 2}, {640, 2, 3}, {64, 3, 4}};
  const MemoryPlan p = plan_memory(b);
  EXPECT_FALSE(plan_has_overlap(b));
  EXPECT_EQ(p.lower_bound_bytes, 640u + 128u);
  EXPECT_EQ(p.arena_bytes, 640u + 128u);
}

TEST(MemoryPlanner, RandomProblemsNeverOverlapAndRespectTheBound) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<PlannedBuffer> b(1 + rng() % 40);
    for (auto& x : b) {
      x.bytes = 1 + rng() % 5000;
      x.first_op = static_cast<int>(rng() % 30);
      x.last_op = x.first_op + static_cast<int>(rng() % 6);
    }
    const MemoryPlan p = plan_memory(b);
    ASSERT_FALSE(plan_has_overlap(b)) << "trial " << trial;
    EXPECT_GE(p.arena_bytes, p.lower_bound_bytes);
    for (const auto& x : b) {
      EXPECT_EQ(x.offset % kAlign, 0u);
      EXPECT_LE(x.offset + x.bytes, p.arena_bytes);
    }
  }
}

TEST(MemoryPlanner, OverlapCheckerCatchesAClash) {
  std::vector<PlannedBuffer> b = {{100, 0, 2}, {100, 1, 3}};
  b[0].offset = 0;
  b[1].offset = 64;
  EXPECT_TRUE(plan_has_overlap(b));
}

}  // namespace
}  // namespace panonav::nn
