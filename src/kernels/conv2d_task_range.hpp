// SPDX-License-Identifier: Apache-2.0
// The share of a packed convolution one task computes: tasks form a grid of block groups
// (output-channel blocks) by tile groups (output-pixel tiles), and each group gets an even,
// contiguous slice. Shared by the fp32 and int8 runners so both split work identically.
#pragma once

namespace panonav::kernels {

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

}  // namespace panonav::kernels
