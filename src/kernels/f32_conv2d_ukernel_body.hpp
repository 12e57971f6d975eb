// SPDX-License-Identifier: Apache-2.0
// The body of every fp32 conv2d micro-kernel, written once over a vector-traits class and
// compiled again in each ISA's file with that ISA's flags. Everything here has internal
// linkage on purpose: the same template compiled with -mavx512f in one object and without it in
// another must never be merged by the linker. Include it only from ukernel .cpp files, after
// defining the traits, and use no std:: function templates here for the same reason.
//
// Traits T provide: V (vector), B (broadcast operand), kLanes, zero(), load(aligned packed
// data), loadu, load_tail(p, n), storeu, store_tail(p, v, n), bcast(const float*),
// fmadd(B a, V b, V c) = a * b + c, add, relu, prelu(v, slopes).
#pragma once

#include <cstddef>
#include <cstdint>

#include "kernels/conv2d_tile_select.hpp"
#include "kernels/f32_conv2d_ukernel.hpp"

namespace panonav::kernels {
namespace {  // NOLINT(google-build-namespaces, cert-dcl59-cpp): see the file comment

// a[i] = the input row of pixel i for tap t: one pointer and a step (uniform table), or M.
template <std::size_t M>
inline void f32_conv2d_tap_rows(const F32Conv2dMicroArgs& p, std::size_t t, const float* (&a)[M]) {
  if (p.a_step != 0) {
#pragma GCC unroll 16
    for (std::size_t i = 0; i < M; ++i) a[i] = p.a[t] + i * p.a_step;
  } else {
#pragma GCC unroll 16
    for (std::size_t i = 0; i < M; ++i) a[i] = p.a[t * M + i];
  }
}

template <class T, std::size_t M, std::size_t NV>
void f32_conv2d_tile(const F32Conv2dMicroArgs& p) {
  using V = typename T::V;
  using B = typename T::B;
  constexpr std::size_t kL = T::kLanes;
  constexpr std::size_t kNrb = NV * kL;
  // Lanes of the last vector that hold real channels (the packed data is padded to kNrb).
  const int tail = static_cast<int>(p.nc - (NV - 1) * kL);

  V acc[M][NV];
  if (p.load_c) {
#pragma GCC unroll 16
    for (std::size_t i = 0; i < M; ++i) {
      const float* ci = p.c + i * p.c_stride;
#pragma GCC unroll 8
      for (std::size_t j = 0; j + 1 < NV; ++j) acc[i][j] = T::loadu(ci + j * kL);
      acc[i][NV - 1] = T::load_tail(ci + (NV - 1) * kL, tail);
    }
  } else {
#pragma GCC unroll 16
    for (std::size_t i = 0; i < M; ++i) {
#pragma GCC unroll 8
      for (std::size_t j = 0; j < NV; ++j) acc[i][j] = T::zero();
    }
  }
  if (p.bias != nullptr) {
#pragma GCC unroll 8
    for (std::size_t j = 0; j < NV; ++j) {
      const V b = T::load(p.bias + j * kL);
#pragma GCC unroll 16
      for (std::size_t i = 0; i < M; ++i) acc[i][j] = T::add(acc[i][j], b);
    }
  }

  const std::size_t kc = p.kc;
  for (std::size_t t = 0; t < p.n_taps; ++t) {
    const float* a[M];
    f32_conv2d_tap_rows<M>(p, t, a);
    const float* w = p.w + static_cast<std::size_t>(p.tap[t]) * kc * kNrb;
    for (std::size_t k = 0; k < p.k_len; ++k) {
      V wv[NV];
#pragma GCC unroll 8
      for (std::size_t j = 0; j < NV; ++j) wv[j] = T::load(w + j * kL);
#pragma GCC unroll 16
      for (std::size_t i = 0; i < M; ++i) {
        const B x = T::bcast(a[i] + k);
#pragma GCC unroll 8
        for (std::size_t j = 0; j < NV; ++j) acc[i][j] = T::fmadd(x, wv[j], acc[i][j]);
      }
      w += kNrb;
    }
  }

  if (!p.last) {
#pragma GCC unroll 16
    for (std::size_t i = 0; i < M; ++i) {
      float* ci = p.c + i * p.c_stride;
#pragma GCC unroll 8
      for (std::size_t j = 0; j + 1 < NV; ++j) T::storeu(ci + j * kL, acc[i][j]);
      T::store_tail(ci + (NV - 1) * kL, acc[i][NV - 1], tail);
    }
    return;
  }

  const B scale = T::bcast(&p.r_scale);
#pragma GCC unroll 16
  for (std::size_t i = 0; i < M; ++i) {
    float* ci = p.c + i * p.c_stride;
    const float* ri = p.residual_mode != ResidualMode::kNone ? p.r + i * p.r_stride : nullptr;
#pragma GCC unroll 8
    for (std::size_t j = 0; j < NV; ++j) {
      const bool full = j + 1 < NV;
      V v = acc[i][j];
      if (p.residual_mode == ResidualMode::kBeforeActivation) {
        const V r = full ? T::loadu(ri + j * kL) : T::load_tail(ri + j * kL, tail);
        v = T::fmadd(scale, r, v);
      }
      if (p.activation == Activation::kRelu) {
        v = T::relu(v);
      } else if (p.activation == Activation::kPrelu) {
        v = T::prelu(v, T::load(p.slopes + j * kL));
      }
      if (p.residual_mode == ResidualMode::kAfterActivation) {
        const V r = full ? T::loadu(ri + j * kL) : T::load_tail(ri + j * kL, tail);
        v = T::fmadd(scale, r, v);
      }
      if (full) {
        T::storeu(ci + j * kL, v);
      } else {
        T::store_tail(ci + j * kL, v, tail);
      }
    }
  }
}

template <class T, std::size_t MR, std::size_t NVMAX>
void f32_conv2d_tile_dispatch(const F32Conv2dMicroArgs& p) {
  conv2d_tile_select<MR, NVMAX>(
      p.m, (p.nc + T::kLanes - 1) / T::kLanes,
      [&p]<std::size_t M, std::size_t NV>() { f32_conv2d_tile<T, M, NV>(p); });
}

}  // namespace
}  // namespace panonav::kernels
