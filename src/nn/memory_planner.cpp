// SPDX-License-Identifier: Apache-2.0
#include "nn/memory_planner.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <numeric>

#include "base/aligned_buffer.hpp"

namespace panonav::nn {
namespace {

bool lifetimes_meet(const PlannedBuffer& a, const PlannedBuffer& b) {
  return a.first_op <= b.last_op && b.first_op <= a.last_op;
}

// Places buffers in `order`, each at the lowest aligned offset free of every already placed
// buffer whose lifetime meets its own. Returns the arena size.
std::size_t place_in_order(std::span<PlannedBuffer> buffers, const std::vector<std::size_t>& order,
                           std::vector<std::size_t>& offsets) {
  offsets.assign(buffers.size(), 0);
  std::size_t arena = 0;
  std::vector<std::size_t> placed;
  std::vector<std::pair<std::size_t, std::size_t>> busy;  // [begin, end) of conflicting buffers
  for (std::size_t idx : order) {
    const PlannedBuffer& buf = buffers[idx];
    busy.clear();
    for (std::size_t p : placed) {
      if (lifetimes_meet(buffers[p], buf)) {
        busy.emplace_back(offsets[p], offsets[p] + align_up(buffers[p].bytes));
      }
    }
    std::sort(busy.begin(), busy.end());
    std::size_t offset = 0;
    const std::size_t need = align_up(buf.bytes);
    for (const auto& [begin, end] : busy) {
      if (offset + need <= begin) break;
      offset = std::max(offset, end);
    }
    offsets[idx] = offset;
    arena = std::max(arena, offset + need);
    placed.push_back(idx);
  }
  return arena;
}

}  // namespace

MemoryPlan plan_memory(std::span<PlannedBuffer> buffers) {
  // Greedy placement is only as good as its order; a few orders cost little at start-up and
  // together land near the lower bound on real graphs. The first (largest first, as TFLM)
  // wins ties, so the plan is deterministic.
  auto duration = [&](std::size_t i) {
    return static_cast<std::size_t>(buffers[i].last_op - buffers[i].first_op + 1);
  };
  using Less = std::function<bool(std::size_t, std::size_t)>;
  const Less orders[] = {
      [&](std::size_t a, std::size_t b) { return buffers[a].bytes > buffers[b].bytes; },
      [&](std::size_t a, std::size_t b) {
        return buffers[a].bytes * duration(a) > buffers[b].bytes * duration(b);
      },
      [&](std::size_t a, std::size_t b) { return duration(a) > duration(b); },
      [&](std::size_t a, std::size_t b) {
        if (buffers[a].first_op != buffers[b].first_op) {
          return buffers[a].first_op < buffers[b].first_op;
        }
        return buffers[a].bytes > buffers[b].bytes;
      },
      [&](std::size_t a, std::size_t b) {
        if (buffers[a].last_op != buffers[b].last_op) {
          return buffers[a].last_op > buffers[b].last_op;
        }
        return buffers[a].bytes > buffers[b].bytes;
      },
  };
  MemoryPlan plan;
  std::vector<std::size_t> best_offsets, offsets;
  plan.arena_bytes = SIZE_MAX;
  for (const Less& less : orders) {
    std::vector<std::size_t> order(buffers.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(), less);
    const std::size_t arena = place_in_order(buffers, order, offsets);
    if (arena < plan.arena_bytes) {
      plan.arena_bytes = arena;
      best_offsets = offsets;
    }
  }
  // Then perturbations of the largest-first order: swap neighbours of similar size, with a
  // fixed seed so every start-up plans the same.
  std::vector<std::size_t> base(buffers.size());
  std::iota(base.begin(), base.end(), std::size_t{0});
  std::stable_sort(base.begin(), base.end(), orders[0]);
  std::uint64_t state = 0x9E3779B97F4A7C15ull;
  for (int trial = 0; trial < 24 && base.size() > 1; ++trial) {
    std::vector<std::size_t> order = base;
    for (std::size_t i = 0; i + 1 < order.size(); ++i) {
      state = state * 6364136223846793005ull + 1442695040888963407ull;
      if ((state >> 61) == 0) std::swap(order[i], order[i + 1]);
    }
    const std::size_t arena = place_in_order(buffers, order, offsets);
    if (arena < plan.arena_bytes) {
      plan.arena_bytes = arena;
      best_offsets = offsets;
    }
  }
  if (buffers.empty()) plan.arena_bytes = 0;
  for (std::size_t i = 0; i < buffers.size(); ++i) buffers[i].offset = best_offsets[i];

  int last = 0;
  for (const auto& b : buffers) last = std::max(last, b.last_op);
  std::vector<std::size_t> live(static_cast<std::size_t>(last) + 2, 0);
  for (const auto& b : buffers) {  // difference array over ops
    live[static_cast<std::size_t>(b.first_op)] += align_up(b.bytes);
    live[static_cast<std::size_t>(b.last_op) + 1] -= align_up(b.bytes);
  }
  std::size_t running = 0;
  for (int op = 0; op <= last; ++op) {
    running += live[static_cast<std::size_t>(op)];
    plan.lower_bound_bytes = std::max(plan.lower_bound_bytes, running);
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
