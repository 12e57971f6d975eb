// SPDX-License-Identifier: Apache-2.0
// The integer arithmetic every int8 kernel shares, written once in scalar form: the rounding
// right shift, requantisation of an int32 accumulator to int8 (with ReLU and PReLU fused), the
// quantisation of floats, and the derivation of integer multipliers from real scales.
// docs/QUANTISATION.md states each rule; tools/fredsnet/qsim.py implements the same rules in
// Python and tests/kernels/s8_qsim_fixture_test.cpp checks that both agree bit for bit.
#pragma once

#include <cstdint>

#include "kernels/conv2d_shape.hpp"
#include "panonav/status.hpp"

namespace panonav::kernels {

// Requantisation multipliers of convolutions must lie in [kS8MinMultiplier, 2^31) (or be 0)
// with right shifts in [kS8MinConvShift, kS8MaxShift]: the real factor is then below 1, so a
// requantised int32 accumulator fits int32 again and the SIMD paths can drop the high half.
inline constexpr std::int32_t kS8MinMultiplier = std::int32_t{1} << 30;
inline constexpr int kS8MinConvShift = 31;
inline constexpr int kS8MaxShift = 62;

// round(p / 2^n) with ties away from zero, exactly, for 1 <= n <= 62 and |p| < 2^62.
// Written in sign-magnitude form; the SIMD kernels use the equivalent biased form
// (p + 2^(n-1) - [p < 0]) >> n, so the two formulations check each other.
inline std::int64_t s8_rounding_rshift(std::int64_t p, int n) {
  const std::int64_t half = std::int64_t{1} << (n - 1);
  return p >= 0 ? (p + half) >> n : -((-p + half) >> n);
}

// Per output channel requantisation of a convolution: real(out) = real(acc) * multiplier *
// 2^-rshift, then the output zero point and the clamp. Pointers are borrowed, [cout] each.
struct S8Requant {
  const std::int32_t* multiplier = nullptr;  // in [2^30, 2^31), or 0
  const std::int32_t* rshift = nullptr;      // in [31, 62]
  // PReLU only: the multiplier and shift applied where the accumulator is negative, i.e.
  // slope[c] * (the positive side's real factor), rounded once. Any sign; |m| in [2^30, 2^31)
  // or 0 (a zero slope).
  const std::int32_t* neg_multiplier = nullptr;
  const std::int32_t* neg_rshift = nullptr;
  std::int32_t zero_point = 0;  // of the output tensor, in [-128, 127]
  std::int32_t qmin = -128;     // clamp after adding the zero point (a fused clamp, if any)
  std::int32_t qmax = 127;
};

// The lower clamp that `activation` implies: ReLU clips at the output zero point (real 0).
inline std::int32_t s8_activation_qmin(const S8Requant& rq, Activation activation) {
  if (activation == Activation::kRelu && rq.zero_point > rq.qmin) return rq.zero_point;
  return rq.qmin;
}

// Requantises one accumulator of output channel c: the branch is chosen by the sign of acc
// (multipliers are positive on the positive side, so that is the sign of the result).
inline std::int8_t s8_requantize(std::int32_t acc, const S8Requant& rq, Activation activation,
                                 int c) {
  const bool neg = activation == Activation::kPrelu && acc < 0;
  const std::int64_t m = neg ? rq.neg_multiplier[c] : rq.multiplier[c];
  const int n = neg ? rq.neg_rshift[c] : rq.rshift[c];
  std::int64_t v = s8_rounding_rshift(static_cast<std::int64_t>(acc) * m, n) + rq.zero_point;
  const std::int64_t lo = s8_activation_qmin(rq, activation);
  if (v < lo) v = lo;
  if (v > rq.qmax) v = rq.qmax;
  return static_cast<std::int8_t>(v);
}

// An integer multiplier and right shift standing for a real factor: real ~ m * 2^-rshift.
struct S8Multiplier {
  std::int32_t multiplier = 0;
  int rshift = kS8MinConvShift;
};

// The real factor of a convolution's requantisation (s_in * s_w[c] / s_out, times the PReLU
// slope on the negative side) as a multiplier in [2^30, 2^31) and a shift in [31, 62]:
// frexp(real) = f * 2^e, m = round_half_away(|f| * 2^31) (2^31 becomes 2^30 with e + 1),
// rshift = 31 - e, m takes real's sign. |real| < 2^-32 gives m = 0 (every product then rounds
// to 0); |real| >= 1 (after rounding) is an error: the quantiser must widen the output scale.
Result<S8Multiplier> s8_conv_multiplier(double real);

// The two multipliers of an int8 add on one common shift: out = z + round((a - za) * ma +
// (b - zb) * mb, rshift). The larger |real| gets a multiplier in [2^30, 2^31), the other the
// same shift; rshift must land in [1, 62] (|real| in [2^-32, 2^30)), else an error.
struct S8AddMultipliers {
  std::int32_t a_multiplier = 0;
  std::int32_t b_multiplier = 0;
  int rshift = kS8MinConvShift;
};
Result<S8AddMultipliers> s8_add_multipliers(double real_a, double real_b);

// q = clamp(round_half_away(x / scale) + zero_point, -128, 127), the division in float (as
// numpy float32 computes it) and the rounding by std::round.
std::int8_t s8_quantize(float x, float scale, std::int32_t zero_point);

// (q - zero_point) * scale in float.
inline float s8_dequantize(std::int8_t q, float scale, std::int32_t zero_point) {
  return static_cast<float>(static_cast<std::int32_t>(q) - zero_point) * scale;
}

}  // namespace panonav::kernels
