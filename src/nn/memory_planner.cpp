// SPDX-License-Identifier: Apache-2.0
#include "nn/memory_planner.hpp"

#include <algorithm>
#include <cstdio>
#include <numeric>

#include "base/aligned_buffer.hpp"

namespace panonav::nn {
namespace {

bool lifetimes_meet(const PlannedBuffer& a, const PlannedBuffer& b) {
  return a.first_op <= b.last_op && b.first_op <= a.last_op;
}

}  // namespace

MemoryPlan plan_memory(std::span<PlannedBuffer> buffers) {
  std::vector<std::size_t> order(buffers.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  // Largest first; ties by earlier first use so the plan is deterministic.
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (buffers[a].bytes != buffers[b].bytes) return buffers[a].bytes > buffers[b].bytes;
    return buffers[a].first_op < buffers[b].first_op;
  });

  MemoryPlan plan;
  std::vector<std::size_t> placed;
  std::vector<std::pair<std::size_t, std::size_t>> busy;  // [begin, end) of conflicting buffers
  for (std::size_t idx : order) {
    PlannedBuffer& buf = buffers[idx];
    busy.clear();
    for (std::size_t p : placed) {
      if (lifetimes_meet(buffers[p], buf)) {
        busy.emplace_back(buffers[p].offset, buffers[p].offset + align_up(buffers[p].bytes));
      }
    }
    std::sort(busy.begin(), busy.end());
    std::size_t offset = 0;
    const std::size_t need = align_up(buf.bytes);
    for (const auto& [begin, end] : busy) {
      if (offset + need <= begin) break;
      offset = std::max(offset, end);
    }
    buf.offset = offset;
    plan.arena_bytes = std::max(plan.arena_bytes, offset + need);
    placed.push_back(idx);
  }

  int last = 0;
  for (const auto& b : buffers) last = std::max(last, b.last_op);
  for (int op = 0; op <= last; ++op) {
    std::size_t live = 0;
    for (const auto& b : buffers) {
      if (b.first_op <= op && op <= b.last_op) live += align_up(b.bytes);
    }
    plan.lower_bound_bytes = std::max(plan.lower_bound_bytes, live);
  }
  return plan;
}

bool plan_has_overlap(std::span<const PlannedBuffer> buffers) {
  for (std::size_t i = 0; i < buffers.size(); ++i) {
    for (std::size_t j = i + 1; j < buffers.size(); ++j) {
      const auto& a = buffers[i];
      const auto& b = buffers[j];
      if (!lifetimes_meet(a, b) || a.bytes == 0 || b.bytes == 0) continue;
      if (a.offset < b.offset + b.bytes && b.offset < a.offset + a.bytes) return true;
    }
  }
  return false;
}

std::string describe_plan(std::span<const PlannedBuffer> buffers) {
  std::string out;
  char line[128];
  for (std::size_t i = 0; i < buffers.size(); ++i) {
    const auto& b = buffers[i];
    std::snprintf(line, sizeof line, "buffer %4zu  offset %12zu  bytes %12zu  ops %4d..%4d\n", i,
                  b.offset, b.bytes, b.first_op, b.last_op);
    out += line;
  }
  return out;
}

}  // namespace panonav::nn
