// SPDX-License-Identifier: Apache-2.0
// Offsets for every activation buffer in one arena, from the buffers' lifetimes.
//
// Greedy, as TensorFlow Lite Micro plans: buffers are placed one by one (largest first, and a
// few other orders, keeping the smallest result); each goes
// at the lowest 64-byte aligned offset where it overlaps no already placed buffer whose
// lifetime (first..last op, inclusive) intersects its own. The lower bound is the largest sum
// of sizes alive at any one op: no plan can be smaller.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace panonav::nn {

struct PlannedBuffer {
  std::size_t bytes = 0;
  int first_op = 0;        // inclusive
  int last_op = 0;         // inclusive
  std::size_t offset = 0;  // set by plan_memory
};

struct MemoryPlan {
  std::size_t arena_bytes = 0;
  std::size_t lower_bound_bytes = 0;
};

// Assigns buffers[i].offset. Allocates scratch (start-up only).
MemoryPlan plan_memory(std::span<PlannedBuffer> buffers);

// True if two buffers alive at the same op share bytes (a planner bug); for tests and checks.
bool plan_has_overlap(std::span<const PlannedBuffer> buffers);

// One line per buffer: offset, size, lifetime — for `panonav bench --plan` and debugging.
std::string describe_plan(std::span<const PlannedBuffer> buffers);

}  // namespace panonav::nn
