// SPDX-License-Identifier: Apache-2.0
// Derivation of integer multipliers from real factors, and float quantisation: the start-up
// side of s8_requant.hpp, spelled exactly as docs/QUANTISATION.md and qsim.py spell it.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>

#include "kernels/s8_requant.hpp"

namespace panonav::kernels {
namespace {

struct Split {
  std::int64_t m = 0;  // |m| in [2^30, 2^31]
  int e = 0;           // |real| ~ |m| * 2^(e - 31)
};

// frexp, then the 31-bit mantissa rounded half away from zero. The product by 2^31 and the
// addition of 0.5 are exact in double (|f| * 2^31 < 2^31 has at most 22 fraction bits).
Split split(double real) {
  int e = 0;
  const double f = std::frexp(std::fabs(real), &e);
  std::int64_t m = static_cast<std::int64_t>(std::floor(f * 2147483648.0 + 0.5));
  if (m == (std::int64_t{1} << 31)) {
    m >>= 1;
    ++e;
  }
  return {m, e};
}

std::string show(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

}  // namespace

Result<S8Multiplier> s8_conv_multiplier(double real) {
  if (!std::isfinite(real)) return invalid_argument("int8 multiplier: real factor is not finite");
  if (real == 0.0) return S8Multiplier{};
  const Split s = split(real);
  const int rshift = 31 - s.e;
  if (rshift < kS8MinConvShift) {
    return invalid_argument("int8 multiplier: |real factor| " + show(real) +
                            " must be below 1 (widen the output scale)");
  }
  if (rshift > kS8MaxShift) return S8Multiplier{};  // below 2^-32: every product rounds to 0
  const auto m = static_cast<std::int32_t>(s.m);
  return S8Multiplier{real < 0 ? -m : m, rshift};
}

Result<S8AddMultipliers> s8_add_multipliers(double real_a, double real_b) {
  if (!std::isfinite(real_a) || !std::isfinite(real_b)) {
    return invalid_argument("int8 add multipliers: real factors must be finite");
  }
  const double big = std::fabs(real_a) > std::fabs(real_b) ? real_a : real_b;
  if (big == 0.0) return S8AddMultipliers{};
  const int rshift = 31 - split(big).e;
  if (rshift < 1 || rshift > kS8MaxShift) {
    return invalid_argument("int8 add multipliers: |real factor| " + show(big) +
                            " outside [2^-32, 2^30)");
  }
  // Each factor on the common scale 2^-rshift, rounded half away from zero; the larger one is
  // exactly split(big).m, the smaller may lose bits (or become 0).
  auto on_scale = [rshift](double r) {
    const double v = std::floor(std::ldexp(std::fabs(r), rshift) + 0.5);
    const auto m = static_cast<std::int64_t>(v);
    return static_cast<std::int32_t>(r < 0 ? -m : m);
  };
  S8AddMultipliers out;
  out.rshift = rshift;
  out.a_multiplier = on_scale(real_a);
  out.b_multiplier = on_scale(real_b);
  if (out.a_multiplier == std::numeric_limits<std::int32_t>::min() ||
      out.b_multiplier == std::numeric_limits<std::int32_t>::min()) {
    return invalid_argument("int8 add multipliers: rounding overflowed");
  }
  return out;
}

std::int8_t s8_quantize(float x, float scale, std::int32_t zero_point) {
  const float v = std::round(x / scale);
  // Clamp in float first: v may be far outside int32 (or NaN, which maps to the zero point).
  float q = v + static_cast<float>(zero_point);
  if (!(q >= -128.0f)) q = std::isnan(q) ? static_cast<float>(zero_point) : -128.0f;
  if (q > 127.0f) q = 127.0f;
  return static_cast<std::int8_t>(q);
}

}  // namespace panonav::kernels
