// SPDX-License-Identifier: Apache-2.0
// The C++ int8 reference against the Python integer simulator (tools/fredsnet/qsim.py) bit for
// bit, on the fixtures tools/make_int8_fixture.py writes to tests/fixtures/int8: input
// quantisation, multipliers derived from the float scales, the convolution with fused
// ReLU/PReLU, and the rescaling add. Every packed micro-kernel this CPU runs is checked too.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "base/aligned_buffer.hpp"
#include "common/npy.hpp"
#include "kernels/s8_add.hpp"
#include "kernels/s8_conv2d.hpp"
#include "kernels/s8_conv2d_packed.hpp"
#include "kernels/s8_requant.hpp"

namespace panonav::kernels {
namespace {

template <typename T>
panonav::testing::NpyArray<T> load(const std::string& name) {
  const std::string path = std::string(PANONAV_FIXTURE_DIR) + "/int8/" + name + ".npy";
  auto r = panonav::testing::read_npy<T>(path);
  EXPECT_TRUE(r.is_ok()) << r.status().to_string();
  return r.is_ok() ? *r : panonav::testing::NpyArray<T>{};
}

std::vector<std::int8_t> narrow(const std::vector<std::int32_t>& v) {
  return {v.begin(), v.end()};
}

class S8QsimConv : public ::testing::TestWithParam<int> {};

TEST_P(S8QsimConv, ReferenceAndPackedMatchTheSimulator) {
  const std::string name = "conv" + std::to_string(GetParam());
  const auto meta = load<std::int32_t>(name + "_meta").data;
  ASSERT_EQ(meta.size(), 14u);
  Conv2dShape s;
  s.in_h = meta[0];
  s.in_w = meta[1];
  s.cin = meta[2];
  s.cout = meta[3];
  s.kh = s.kw = meta[4];
  s.stride = meta[5];
  s.pad = meta[6];
  s.padding = meta[7] ? Padding::kCircular : Padding::kZero;
  s.out_h = (s.in_h + 2 * s.pad - s.kh) / s.stride + 1;
  s.out_w = (s.in_w + 2 * s.pad - s.kw) / s.stride + 1;
  const auto act = static_cast<Activation>(meta[8]);
  const std::int32_t z_in = meta[9], z_out = meta[10];

  // Input quantisation: float input, scale and zero point -> the simulator's int8 input.
  const auto x = load<float>(name + "_x").data;
  const auto xq = narrow(load<std::int32_t>(name + "_xq").data);
  const auto scales = load<float>(name + "_scales").data;  // s_in, s_out, s_w[cout], slopes
  ASSERT_EQ(scales.size(), 2u + 2u * s.cout);
  ASSERT_EQ(x.size(), xq.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    ASSERT_EQ(s8_quantize(x[i], scales[0], z_in), xq[i]) << "input " << i;
  }

  // Multipliers: re-derived from the float scales exactly as qsim does (double arithmetic).
  const auto requant = load<std::int32_t>(name + "_requant").data;  // [4][cout]
  ASSERT_EQ(requant.size(), 4u * s.cout);
  for (int c = 0; c < s.cout; ++c) {
    const double real = static_cast<double>(scales[0]) * static_cast<double>(scales[2 + c]) /
                        static_cast<double>(scales[1]);
    const S8Multiplier pos = *s8_conv_multiplier(real);
    EXPECT_EQ(pos.multiplier, requant[c]) << "channel " << c;
    EXPECT_EQ(pos.rshift, requant[s.cout + c]) << "channel " << c;
    if (act == Activation::kPrelu) {
      const S8Multiplier neg =
          *s8_conv_multiplier(real * static_cast<double>(scales[2 + s.cout + c]));
      EXPECT_EQ(neg.multiplier, requant[2 * s.cout + c]) << "channel " << c;
      EXPECT_EQ(neg.rshift, requant[3 * s.cout + c]) << "channel " << c;
    }
  }

  const auto w = narrow(load<std::int32_t>(name + "_w").data);
  const auto bias = load<std::int32_t>(name + "_bias").data;
  const auto want = narrow(load<std::int32_t>(name + "_out").data);
  ASSERT_EQ(want.size(), static_cast<std::size_t>(s.out_h) * s.out_w * s.cout);
  S8Conv2dParams p;
  p.shape = s;
  p.weights = w.data();
  p.bias = bias.data();
  p.in_zero_point = z_in;
  p.activation = act;
  p.requant.multiplier = requant.data();
  p.requant.rshift = requant.data() + s.cout;
  p.requant.neg_multiplier = requant.data() + 2 * s.cout;
  p.requant.neg_rshift = requant.data() + 3 * s.cout;
  p.requant.zero_point = z_out;
  p.requant.qmin = meta[11];
  p.requant.qmax = meta[12];
  S8Conv2dArgs a;
  a.in = xq.data();
  a.in_pixel_stride = s.cin;
  std::vector<std::int8_t> out(want.size(), 0);
  a.out = out.data();
  a.out_pixel_stride = s.cout;
  s8_conv2d__scalar(p, a, 0, s.out_h);
  EXPECT_EQ(out, want) << "reference";

  for (const S8Conv2dUkernel& k : s8_conv2d_ukernels()) {
    if (!s8_conv2d_ukernel_usable(k)) continue;
    AlignedBuffer buf(s8_conv2d_packed_bytes(s, k));
    PackedS8Conv2d packed;
    ASSERT_TRUE(s8_conv2d_pack(p, k, buf.span(), &packed).is_ok()) << k.name;
    std::vector<std::int8_t> got(want.size(), 0);
    a.out = got.data();
    std::vector<std::byte> scratch(s8_conv2d_scratch_bytes(packed));
    s8_conv2d_run(packed, a, S8Conv2dTasks{}, 0, scratch.data());
    EXPECT_EQ(got, want) << k.name;
  }
}

INSTANTIATE_TEST_SUITE_P(Fixtures, S8QsimConv, ::testing::Range(0, 6));

class S8QsimAdd : public ::testing::TestWithParam<int> {};

TEST_P(S8QsimAdd, ReferenceMatchesTheSimulator) {
  const std::string name = "add" + std::to_string(GetParam());
  const auto meta = load<std::int32_t>(name + "_meta").data;  // za zb zo qmin qmax ma mb sh
  ASSERT_EQ(meta.size(), 8u);
  const auto sc = load<float>(name + "_scales").data;  // s_a, s_b, s_out, alpha
  ASSERT_EQ(sc.size(), 4u);
  const S8AddMultipliers m = *s8_add_multipliers(
      static_cast<double>(sc[0]) / static_cast<double>(sc[2]),
      static_cast<double>(sc[3]) * static_cast<double>(sc[1]) / static_cast<double>(sc[2]));
  EXPECT_EQ(m.a_multiplier, meta[5]);
  EXPECT_EQ(m.b_multiplier, meta[6]);
  EXPECT_EQ(m.rshift, meta[7]);
  auto a_arr = load<std::int32_t>(name + "_a");
  auto a = narrow(a_arr.data);
  auto b = narrow(load<std::int32_t>(name + "_b").data);
  const auto want = narrow(load<std::int32_t>(name + "_out").data);
  ASSERT_EQ(a_arr.shape.size(), 3u);
  const int h = static_cast<int>(a_arr.dim(0)), w = static_cast<int>(a_arr.dim(1));
  const int c = static_cast<int>(a_arr.dim(2));
  std::vector<std::int8_t> out(want.size());
  S8AddParams p;
  p.a_zero_point = meta[0];
  p.b_zero_point = meta[1];
  p.out_zero_point = meta[2];
  p.qmin = meta[3];
  p.qmax = meta[4];
  p.a_multiplier = meta[5];
  p.b_multiplier = meta[6];
  p.rshift = meta[7];
  const auto sc_ = static_cast<std::size_t>(c);
  s8_add__scalar({a.data(), h, w, c, sc_}, {b.data(), h, w, c, sc_}, {out.data(), h, w, c, sc_}, p,
                 0, h);
  EXPECT_EQ(out, want);
}

INSTANTIATE_TEST_SUITE_P(Fixtures, S8QsimAdd, ::testing::Range(0, 3));

}  // namespace
}  // namespace panonav::kernels
