// SPDX-License-Identifier: Apache-2.0
// Tensors and exact-arithmetic helpers shared by the int8 pointwise tests.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "kernels/f32_pointwise.hpp"
#include "kernels/s8_pointwise.hpp"
#include "kernels/s8_requant.hpp"

namespace panonav::kernels::testing {

struct S8Tensor {
  std::vector<std::int8_t> data;
  S8View view;
  S8Tensor(int h, int w, int c) : data(static_cast<std::size_t>(h) * w * c) {
    view = S8View{data.data(), h, w, c, static_cast<std::size_t>(c)};
  }
};

struct F32Tensor {
  std::vector<float> data;
  F32View view;
  F32Tensor(int h, int w, int c) : data(static_cast<std::size_t>(h) * w * c) {
    view = F32View{data.data(), h, w, c, static_cast<std::size_t>(c)};
  }
};

inline void fill(S8Tensor& t, std::mt19937& rng) {
  std::uniform_int_distribution<int> d(-128, 127);
  for (auto& v : t.data) v = static_cast<std::int8_t>(d(rng));
}

inline F32Tensor dequantized(const S8Tensor& t, float s, int z) {
  F32Tensor f(t.view.h, t.view.w, t.view.c);
  for (std::size_t i = 0; i < t.data.size(); ++i) f.data[i] = s8_dequantize(t.data[i], s, z);
  return f;
}

// Half away from zero, as the scheme rounds.
inline long long round_away(double v) {
  return static_cast<long long>(v >= 0 ? std::floor(v + 0.5) : -std::floor(-v + 0.5));
}

inline int clamp8(long long v) {
  return static_cast<int>(v < -128 ? -128 : v > 127 ? 127 : v);
}

}  // namespace panonav::kernels::testing
