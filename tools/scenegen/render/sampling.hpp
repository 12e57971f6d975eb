// SPDX-License-Identifier: Apache-2.0
// Random numbers and sample patterns of the renderer. Every pixel draws from its own stream,
// keyed by (scene seed, pixel index, purpose), so the image does not depend on which thread drew
// which pixel or in what order.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <utility>

#include "render/vec3.hpp"

namespace panonav::scenegen {

// A finaliser of splitmix64: a bijection of 64 bits that mixes every input bit into every
// output bit, which is what makes a counter usable as a random stream.
inline std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

inline std::uint64_t hash_key(std::uint64_t seed, std::uint64_t a, std::uint64_t b = 0) {
  return mix64(mix64(mix64(seed + 0x9E3779B97F4A7C15ull) ^ a) + b * 0x9E3779B97F4A7C15ull);
}

// A counter-based stream: the n-th number is a hash of (key, n).
class PixelRng {
 public:
  explicit PixelRng(std::uint64_t key) : key_(key) {}
  std::uint64_t next() { return mix64(key_ + (++counter_) * 0x9E3779B97F4A7C15ull); }
  std::uint32_t next_u32() { return static_cast<std::uint32_t>(next() >> 32); }
  // In [0, 1): 24 bits, so that the float is exact and never rounds up to 1.
  float unit() { return static_cast<float>(next() >> 40) * 0x1.0p-24f; }
  // In [0, n): the high half of a 32 x 32-bit product instead of a division, which would cost
  // more than the rest of a shuffle step.
  int below(int n) {
    return static_cast<int>(
        (static_cast<std::uint64_t>(next_u32()) * static_cast<std::uint32_t>(n)) >> 32);
  }
  // Two independent standard normal deviates (Box-Muller).
  void normal_pair(float& a, float& b) {
    const float u1 = 1.0f - unit();  // (0, 1]: log stays finite
    const float r = std::sqrt(-2.0f * std::log(u1));
    const float phi = 2.0f * std::numbers::pi_v<float> * unit();
    a = r * std::cos(phi);
    b = r * std::sin(phi);
  }

 private:
  std::uint64_t key_;
  std::uint64_t counter_ = 0;
};

struct Point2f {
  float x = 0.0f, y = 0.0f;
};

// The radical inverse of `i` in base 2 as a 32-bit fraction (the van der Corput sequence).
inline std::uint32_t bit_reverse(std::uint32_t i) {
  i = (i << 16) | (i >> 16);
  i = ((i & 0x00FF00FFu) << 8) | ((i & 0xFF00FF00u) >> 8);
  i = ((i & 0x0F0F0F0Fu) << 4) | ((i & 0xF0F0F0F0u) >> 4);
  i = ((i & 0x33333333u) << 2) | ((i & 0xCCCCCCCCu) >> 2);
  i = ((i & 0x55555555u) << 1) | ((i & 0xAAAAAAAAu) >> 1);
  return i;
}

// The second dimension of Sobol's sequence: with bit_reverse it forms a (0, 2)-sequence, so any
// 2^k consecutive points put one point in each of the 2^k cells of every grid of 2^a x 2^b
// rectangles (a + b = k): stratified in x, y and jointly, for any power-of-two count.
inline std::uint32_t sobol_second(std::uint32_t i) {
  std::uint32_t v = 1u << 31;
  std::uint32_t r = 0;
  for (; i != 0; i >>= 1, v ^= v >> 1) {
    if (i & 1u) r ^= v;
  }
  return r;
}

// `n` points stratified over [0, 1)^2, randomised per pixel: the digits are scrambled by XOR
// with random masks (which keeps the stratification) and the order is shuffled, so that the
// points of one dimension are not paired with the same points of another in every pixel.
inline void stratified_points(PixelRng& rng, int n, Point2f* out) {
  const std::uint32_t sx = rng.next_u32(), sy = rng.next_u32();
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::uint32_t>(i);
    out[i] = {static_cast<float>((bit_reverse(k) ^ sx) >> 8) * 0x1.0p-24f,
              static_cast<float>((sobol_second(k) ^ sy) >> 8) * 0x1.0p-24f};
  }
  for (int i = n - 1; i > 0; --i) std::swap(out[i], out[rng.below(i + 1)]);
}

// An orthonormal basis around the unit vector n (Duff et al.'s branchless construction).
inline void basis_around(Vec3f n, Vec3f& t, Vec3f& b) {
  const float sign = std::copysign(1.0f, n.z);
  const float a = -1.0f / (sign + n.z);
  const float c = n.x * n.y * a;
  t = {1.0f + sign * n.x * n.x * a, sign * c, -sign * n.x};
  b = {c, sign + n.y * n.y * a, -n.y};
}

// A direction about n with density cos(theta) / pi, from a point of the unit square.
inline Vec3f cosine_direction(Vec3f n, Point2f p) {
  const float r = std::sqrt(p.x);
  const float phi = 2.0f * std::numbers::pi_v<float> * p.y;
  Vec3f t, b;
  basis_around(n, t, b);
  const float z = std::sqrt(std::max(0.0f, 1.0f - p.x));
  return t * (r * std::cos(phi)) + b * (r * std::sin(phi)) + n * z;
}

}  // namespace panonav::scenegen
