// SPDX-License-Identifier: Apache-2.0
// A seeded generator whose output is fixed by this file alone: the standard distributions are
// implementation-defined, so scenes made with them would differ between standard libraries.
#pragma once

#include <cstdint>

namespace panonav::scenegen {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}

  // splitmix64: full period over 2^64 and good enough mixing for scene layout.
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  // In [0, 1), from the top 53 bits so every value is exact in a double.
  double unit() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * unit(); }
  // In [lo, hi], both inclusive.
  int integer(int lo, int hi) {
    return lo + static_cast<int>(next() % static_cast<std::uint64_t>(hi - lo + 1));
  }
  bool chance(double p) { return unit() < p; }

 private:
  std::uint64_t state_;
};

}  // namespace panonav::scenegen
