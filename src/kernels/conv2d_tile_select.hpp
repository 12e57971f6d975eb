// SPDX-License-Identifier: Apache-2.0
// The run-time choice of a micro-kernel's register tile, shared by the fp32 and int8 bodies:
// the tile (M pixels by N vectors or channels) must be a compile-time constant for its
// accumulators to live in registers, so every (M, N) up to the ukernel's maximum is
// instantiated and one of them is called per tile. Internal linkage on purpose, as in
// f32_conv2d_ukernel_body.hpp: it is compiled again with each ISA's flags.
#pragma once

#include <cstddef>

namespace panonav::kernels {
namespace {  // NOLINT(google-build-namespaces, cert-dcl59-cpp): see the file comment

template <std::size_t M, std::size_t N, class Tile>
void conv2d_tile_by_n(std::size_t n, const Tile& tile) {
  if constexpr (N >= 1) {
    if (n == N) {
      tile.template operator()<M, N>();
      return;
    }
    conv2d_tile_by_n<M, N - 1>(n, tile);
  }
}

// tile.template operator()<m, n>() for 1 <= m <= MR and 1 <= n <= NMAX given at run time.
template <std::size_t MR, std::size_t NMAX, class Tile>
void conv2d_tile_select(std::size_t m, std::size_t n, const Tile& tile) {
  if constexpr (MR >= 1) {
    if (m == MR) {
      conv2d_tile_by_n<MR, NMAX>(n, tile);
      return;
    }
    conv2d_tile_select<MR - 1, NMAX>(m, n, tile);
  }
}

}  // namespace
}  // namespace panonav::kernels
