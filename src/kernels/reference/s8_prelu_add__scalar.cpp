// SPDX-License-Identifier: Apache-2.0
#include <cmath>
#include <cstdlib>

#include "kernels/reference/pointwise_rows.hpp"
#include "kernels/s8_pointwise.hpp"
#include "kernels/s8_requant.hpp"

namespace panonav::kernels {

Status s8_prelu_add_params(float a_scale, std::int32_t a_zp, const float* slopes, int channels,
                           float b_scale, std::int32_t b_zp, float out_scale, std::int32_t out_zp,
                           std::int32_t* neg_multipliers, S8PreluAddParams* out) {
  const double pos = static_cast<double>(a_scale) / static_cast<double>(out_scale);
  const double rb = static_cast<double>(b_scale) / static_cast<double>(out_scale);
  double big = pos;
  for (int c = 0; c < channels; ++c) {
    const double r = static_cast<double>(slopes[c]) * pos;
    if (!std::isfinite(r)) return invalid_argument("int8 PReLU add: slope is not finite");
    if (std::fabs(r) > std::fabs(big)) big = r;
  }
  // The common shift is the one s8_add_multipliers gives the largest factor; every other
  // factor, no larger in magnitude, then rounds to at most that multiplier (< 2^31).
  PANONAV_ASSIGN_OR_RETURN(S8AddMultipliers m, s8_add_multipliers(big, rb));
  auto on_scale = [&](double r) {
    const double v = std::floor(std::ldexp(std::fabs(r), m.rshift) + 0.5);
    const auto q = static_cast<std::int64_t>(v);
    return static_cast<std::int32_t>(r < 0 ? -q : q);
  };
  out->a_zero_point = a_zp;
  out->b_zero_point = b_zp;
  out->a_multiplier = on_scale(pos);
  out->b_multiplier = m.b_multiplier;
  out->rshift = m.rshift;
  out->out_zero_point = out_zp;
  for (int c = 0; c < channels; ++c) {
    neg_multipliers[c] = on_scale(static_cast<double>(slopes[c]) * pos);
  }
  out->a_neg_multiplier = neg_multipliers;
  return Status::ok();
}

void s8_prelu_add__scalar(const S8View& a, const S8View& b, const S8View& out,
                          const S8PreluAddParams& p, int row_begin, int row_end) {
  binary_rows(a, b, out, row_begin, row_end, [&p](std::int8_t va, std::int8_t vb, int c) {
    const std::int64_t da = va - p.a_zero_point;
    const std::int64_t ma = da < 0 ? p.a_neg_multiplier[c] : p.a_multiplier;
    const std::int64_t sum = da * ma + std::int64_t{vb - p.b_zero_point} * p.b_multiplier;
    std::int64_t v = s8_rounding_rshift(sum, p.rshift) + p.out_zero_point;
    if (v < -128) v = -128;
    if (v > 127) v = 127;
    return static_cast<std::int8_t>(v);
  });
}

}  // namespace panonav::kernels
