// SPDX-License-Identifier: Apache-2.0
// The body of the kDot micro-kernels: lanes run along input channels, one accumulator per
// (pixel, output channel), reduced across lanes once per tile. Same rules as
// f32_conv2d_ukernel_body.hpp: internal linkage, included only from ukernel .cpp files after
// the traits, no std:: function templates. Traits additionally provide fmadd_v(V a, V b, V c)
// = a * b + c and reduce_add(V) -> float (a fixed order, so the bits are deterministic).
#pragma once

#include <cstddef>
#include <cstdint>

#include "kernels/conv2d_tile_select.hpp"
#include "kernels/f32_conv2d_ukernel.hpp"
#include "kernels/f32_conv2d_ukernel_body.hpp"  // f32_conv2d_tap_rows

namespace panonav::kernels {
namespace {  // NOLINT(google-build-namespaces, cert-dcl59-cpp): see the file comment

template <class T, std::size_t M, std::size_t NC>
void f32_conv2d_dot_tile(const F32Conv2dMicroArgs& p) {
  using V = typename T::V;
  constexpr std::size_t kL = T::kLanes;
  const std::size_t full = p.k_len / kL;
  const int rem = static_cast<int>(p.k_len - full * kL);
  const std::size_t tap_vectors = (p.kc + kL - 1) / kL;

  V acc[M][NC];
#pragma GCC unroll 16
  for (std::size_t i = 0; i < M; ++i) {
#pragma GCC unroll 8
    for (std::size_t j = 0; j < NC; ++j) acc[i][j] = T::zero();
  }

  for (std::size_t t = 0; t < p.n_taps; ++t) {
    const float* a[M];
    f32_conv2d_tap_rows<M>(p, t, a);
    const float* w = p.w + static_cast<std::size_t>(p.tap[t]) * tap_vectors * NC * kL;
    // Whichever operand is fewer stays in registers across the other loop.
    auto step = [&](std::size_t off, auto load_x) {
      if constexpr (NC <= M) {
        V wv[NC];
#pragma GCC unroll 8
        for (std::size_t j = 0; j < NC; ++j) wv[j] = T::load(w + j * kL);
#pragma GCC unroll 16
        for (std::size_t i = 0; i < M; ++i) {
          const V x = load_x(a[i] + off);
#pragma GCC unroll 8
          for (std::size_t j = 0; j < NC; ++j) acc[i][j] = T::fmadd_v(x, wv[j], acc[i][j]);
        }
      } else {
        V x[M];
#pragma GCC unroll 16
        for (std::size_t i = 0; i < M; ++i) x[i] = load_x(a[i] + off);
#pragma GCC unroll 8
        for (std::size_t j = 0; j < NC; ++j) {
          const V wv = T::load(w + j * kL);
#pragma GCC unroll 16
          for (std::size_t i = 0; i < M; ++i) acc[i][j] = T::fmadd_v(x[i], wv, acc[i][j]);
        }
      }
      w += NC * kL;
    };
    for (std::size_t v = 0; v < full; ++v) {
      step(v * kL, [](const float* q) { return T::loadu(q); });
    }
    if (rem > 0) {
      step(full * kL, [rem](const float* q) { return T::load_tail(q, rem); });
    }
  }

  // Per element now, in scalar: start (old output and bias) + dot product, then the epilogue.
#pragma GCC unroll 16
  for (std::size_t i = 0; i < M; ++i) {
    float* ci = p.c + i * p.c_stride;
    const float* ri = p.residual_mode != ResidualMode::kNone ? p.r + i * p.r_stride : nullptr;
#pragma GCC unroll 8
    for (std::size_t j = 0; j < NC; ++j) {
      float v = p.load_c ? ci[j] : 0.0f;
      if (p.bias != nullptr) v += p.bias[j];
      v += T::reduce_add(acc[i][j]);
      if (p.last) {
        if (p.residual_mode == ResidualMode::kBeforeActivation) v += p.r_scale * ri[j];
        if (p.activation == Activation::kRelu) {
          v = v > 0.0f ? v : 0.0f;
        } else if (p.activation == Activation::kPrelu) {
          v = v > 0.0f ? v : p.slopes[j] * v;
        }
        if (p.residual_mode == ResidualMode::kAfterActivation) v += p.r_scale * ri[j];
      }
      ci[j] = v;
    }
  }
}

template <class T, std::size_t MR, std::size_t NCMAX>
void f32_conv2d_dot_tile_dispatch(const F32Conv2dMicroArgs& p) {
  conv2d_tile_select<MR, NCMAX>(
      p.m, p.nc, [&p]<std::size_t M, std::size_t NC>() { f32_conv2d_dot_tile<T, M, NC>(p); });
}

}  // namespace
}  // namespace panonav::kernels
