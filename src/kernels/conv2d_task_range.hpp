// SPDX-License-Identifier: Apache-2.0
// The share of a packed convolution one task computes: tasks form a grid of block groups
// (output-channel blocks) by tile groups (output-pixel tiles), and each group gets an even,
// contiguous slice. Shared by the fp32 and int8 runners so both split work identically.
#pragma once

#include <algorithm>
#include <cassert>

#include "kernels/conv2d_shape.hpp"

namespace panonav::kernels {

// How many tasks to cut a convolution into for `threads` threads: tasks_per_thread each for
// load balance, but none smaller than min_task_macs (the pool's hand-off would dominate), at
// least one per thread and at most one per (tile, block).
inline long long conv2d_task_target(const Conv2dShape& s, int tiles, int blocks, int threads,
                                    int tasks_per_thread, double min_task_macs) {
  const double macs = static_cast<double>(s.out_h) * s.out_w * s.cout * s.kh * s.kw * s.cin;
  const long long most = static_cast<long long>(tiles) * blocks;
  long long target = static_cast<long long>(threads) * tasks_per_thread;
  target = std::min<long long>(target, std::max<long long>(threads, macs / min_task_macs));
  return std::clamp<long long>(target, 1, most);
}

struct Conv2dTaskRange {
  int block_begin = 0;
  int block_end = 0;
  int tile_begin = 0;
  int tile_end = 0;
};

inline Conv2dTaskRange conv2d_task_range(int blocks, int tiles, int block_groups, int tile_groups,
                                         int task) {
  const int bg = task % block_groups;
  const int tg = task / block_groups;
  auto slice = [](int n, int i, int groups) {
    return static_cast<int>(static_cast<long long>(n) * i / groups);
  };
  return {slice(blocks, bg, block_groups), slice(blocks, bg + 1, block_groups),
          slice(tiles, tg, tile_groups), slice(tiles, tg + 1, tile_groups)};
}

// Task `task` of a packed convolution (PackedConv2d with F32Conv2dTasks, or PackedS8Conv2d
// with S8Conv2dTasks), checked against the plan in debug builds.
template <typename Packed, typename Tasks>
Conv2dTaskRange conv2d_task_of(const Packed& packed, const Tasks& tasks, int task) {
  assert(packed.ukernel != nullptr);
  assert(task >= 0 && task < tasks.count());
  return conv2d_task_range(packed.blocks, packed.tiles, tasks.block_groups, tasks.tile_groups,
                           task);
}

}  // namespace panonav::kernels
