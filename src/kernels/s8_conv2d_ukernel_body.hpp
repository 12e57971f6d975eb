// SPDX-License-Identifier: Apache-2.0
// The body of every int8 conv2d micro-kernel, written once over a traits class and compiled
// again in each ISA's file with that ISA's flags. As in f32_conv2d_ukernel_body.hpp,
// everything here has internal linkage on purpose (the same template compiled with different
// -m flags must never be merged by the linker) and uses no std:: function templates.
//
// Traits T provide: Acc (kLanes int32 accumulators), W (one vector of packed weights: kLanes
// channels x kGroup inputs), X (one input group broadcast), kLanes, kGroup,
// load_bias(const int32_t*), load_w(const int8_t*), bcast(const int8_t*) (kGroup bytes),
// bcast_tail(const int8_t*, int n) (n < kGroup bytes, the rest as zero), dot(Acc, X, W) and
// store(int8_t* dst, Acc, const S8Conv2dMicroArgs&, size_t c0, size_t n): requantise lanes
// for channels c0.. and store the first n.
#pragma once

#include <cstddef>
#include <cstdint>

#include "kernels/conv2d_tile_select.hpp"
#include "kernels/s8_conv2d_ukernel.hpp"

namespace panonav::kernels {
namespace {  // NOLINT(google-build-namespaces, cert-dcl59-cpp): see the file comment

template <class T, std::size_t M, std::size_t NV>
void s8_conv2d_tile(const S8Conv2dMicroArgs& p) {
  using Acc = typename T::Acc;
  using W = typename T::W;
  using X = typename T::X;
  constexpr std::size_t kL = T::kLanes;
  constexpr std::size_t kG = T::kGroup;

  Acc acc[M][NV];
#pragma GCC unroll 8
  for (std::size_t j = 0; j < NV; ++j) {
    const Acc b = T::load_bias(p.bias + j * kL);
#pragma GCC unroll 16
    for (std::size_t i = 0; i < M; ++i) acc[i][j] = b;
  }

  const std::size_t full = p.kc / kG;
  const int rem = static_cast<int>(p.kc - full * kG);
  for (std::size_t t = 0; t < p.n_taps; ++t) {
    const std::int8_t* a[M];
#pragma GCC unroll 16
    for (std::size_t i = 0; i < M; ++i) a[i] = p.a[t * M + i];
    const std::int8_t* w = p.w + t * p.w_tap_stride;
    for (std::size_t g = 0; g < full; ++g) {
      W wv[NV];
#pragma GCC unroll 8
      for (std::size_t j = 0; j < NV; ++j) wv[j] = T::load_w(w + j * kL * kG);
#pragma GCC unroll 16
      for (std::size_t i = 0; i < M; ++i) {
        const X x = T::bcast(a[i]);
        a[i] += kG;
#pragma GCC unroll 8
        for (std::size_t j = 0; j < NV; ++j) acc[i][j] = T::dot(acc[i][j], x, wv[j]);
      }
      w += p.w_group_stride;
    }
  }
  // The partial last group of input channels in a pass of its own, so that the main loop
  // above stays simple enough for every accumulator to live in a register.
  for (std::size_t t = 0; rem > 0 && t < p.n_taps; ++t) {
    const std::int8_t* w = p.w + t * p.w_tap_stride + full * p.w_group_stride;
    W wv[NV];
#pragma GCC unroll 8
    for (std::size_t j = 0; j < NV; ++j) wv[j] = T::load_w(w + j * kL * kG);
#pragma GCC unroll 16
    for (std::size_t i = 0; i < M; ++i) {
      const X x = T::bcast_tail(p.a[t * M + i] + full * kG, rem);
#pragma GCC unroll 8
      for (std::size_t j = 0; j < NV; ++j) acc[i][j] = T::dot(acc[i][j], x, wv[j]);
    }
  }

#pragma GCC unroll 16
  for (std::size_t i = 0; i < M; ++i) {
    std::int8_t* ci = p.c + i * p.c_stride;
#pragma GCC unroll 8
    for (std::size_t j = 0; j < NV; ++j) {
      const std::size_t c0 = j * kL;
      const std::size_t n = p.nc - c0 < kL ? p.nc - c0 : kL;
      T::store(ci + c0, acc[i][j], p, c0, n);
    }
  }
}

template <class T, std::size_t MR, std::size_t NVMAX>
void s8_conv2d_tile_dispatch(const S8Conv2dMicroArgs& p) {
  conv2d_tile_select<MR, NVMAX>(
      p.m, (p.nc + T::kLanes - 1) / T::kLanes,
      [&p]<std::size_t M, std::size_t NV>() { s8_conv2d_tile<T, M, NV>(p); });
}

}  // namespace
}  // namespace panonav::kernels
