// SPDX-License-Identifier: Apache-2.0
// Portable packed int8 micro-kernel: the fallback of every architecture, and a check of the
// driver's packing (groups of 4 with a tail, zero-point correction, padded blocks) apart
// from any SIMD code. Sums in uint32 so that wrapping is defined, as the vector lanes wrap.
#include <cstring>

#include "kernels/s8_conv2d_ukernel_body.hpp"
#include "kernels/s8_requant.hpp"

namespace panonav::kernels {
namespace {

struct ScalarTraits {
  struct Group {
    std::int8_t v[4];
  };
  using Acc = std::uint32_t;
  using W = Group;
  using X = Group;
  static constexpr std::size_t kLanes = 1;
  static constexpr std::size_t kGroup = 4;
  static Acc load_bias(const std::int32_t* p) { return static_cast<std::uint32_t>(*p); }
  static W load_w(const std::int8_t* w) {
    Group g;
    std::memcpy(g.v, w, 4);
    return g;
  }
  static X bcast(const std::int8_t* x) { return load_w(x); }
  static X bcast_tail(const std::int8_t* x, int n) {
    Group g{};
    for (int e = 0; e < n; ++e) g.v[e] = x[e];
    return g;
  }
  static Acc dot(Acc acc, X x, W w) {
    for (int e = 0; e < 4; ++e) {
      acc += static_cast<std::uint32_t>(std::int32_t{x.v[e]} * std::int32_t{w.v[e]});
    }
    return acc;
  }
  static void store(std::int8_t* dst, Acc acc, const S8Conv2dMicroArgs& p, std::size_t c0,
                    std::size_t /*n*/) {
    S8Requant rq;
    rq.multiplier = p.multiplier;
    rq.rshift = p.rshift;
    rq.neg_multiplier = p.neg_multiplier;
    rq.neg_rshift = p.neg_rshift;
    rq.zero_point = p.zero_point;
    rq.qmin = p.qmin;
    rq.qmax = p.qmax;
    // The neg_* arrays equal the positive ones unless the layer is PReLU, so kPrelu is right
    // for every layer here; ReLU is already in qmin.
    *dst =
        s8_requantize(static_cast<std::int32_t>(acc), rq, Activation::kPrelu, static_cast<int>(c0));
  }
};

}  // namespace

void s8_conv2d_ukernel_4x4c4__scalar(const S8Conv2dMicroArgs& p) {
  s8_conv2d_tile_dispatch<ScalarTraits, 4, 4>(p);
}

}  // namespace panonav::kernels
