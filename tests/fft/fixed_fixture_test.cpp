// SPDX-License-Identifier: Apache-2.0
// The C++ integer spectral path against the Python integer model (tools/fredsnet/qfft.py) bit
// for bit, on the fixtures tools/make_fixed_fft_fixture.py writes to tests/fixtures/fixed_fft:
// the forward transform, the inverse, and the whole spectral block (per band int8 mid conv
// with PReLU, inverse, requantised r + a), with 1 and several channel slices; the block's
// kernels allocate nothing.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "base/aligned_buffer.hpp"
#include "common/alloc_counter.hpp"
#include "common/npy.hpp"
#include "spectral_study/fixed_rfft2.hpp"
#include "spectral_study/spectral_s8.hpp"

namespace panonav::fft {
namespace {

constexpr int kCases = 9;

template <typename T>
std::vector<T> load(const std::string& name) {
  const std::string path = std::string(PANONAV_FIXTURE_DIR) + "/fixed_fft/" + name + ".npy";
  auto r = panonav::testing::read_npy<T>(path);
  EXPECT_TRUE(r.is_ok()) << r.status().to_string();
  return r.is_ok() ? r->data : std::vector<T>{};
}

std::vector<std::int8_t> narrow(const std::vector<std::int32_t>& v) {
  return {v.begin(), v.end()};
}

class FixedFixture : public ::testing::TestWithParam<int> {};

TEST_P(FixedFixture, KernelsMatchTheIntegerModel) {
  const std::string tag = "case" + std::to_string(GetParam()) + "_";
  const auto meta = load<std::int32_t>(tag + "meta");
  ASSERT_EQ(meta.size(), 10u);
  const int h = meta[0], w = meta[1], c = meta[2];
  const std::int32_t z_a = meta[3];
  const auto a = narrow(load<std::int32_t>(tag + "a"));
  AlignedBuffer storage(FixedRfft2Plan::persistent_bytes(h, w));
  FixedRfft2Plan plan;
  ASSERT_TRUE(plan.init(h, w, storage.span()).is_ok());
  EXPECT_EQ(plan.frac_bits(), meta[4]);
  const int wf2 = plan.spectrum_width();
  const std::size_t cs = static_cast<std::size_t>(c);
  AlignedBuffer scratch(FixedRfft2Plan::scratch_bytes(h, w, c));

  // Forward, whole and split into two channel slices (as two threads would run it).
  const auto spec_ref = load<std::int32_t>(tag + "spec");
  std::vector<std::int32_t> spec(static_cast<std::size_t>(h) * wf2 * cs);
  plan.forward(a.data(), cs, z_a, spec.data(), cs, 0, c, scratch.span());
  EXPECT_EQ(spec, spec_ref);
  if (c > 1) {
    std::vector<std::int32_t> split(spec.size());
    plan.forward(a.data(), cs, z_a, split.data(), cs, 0, 1, scratch.span());
    plan.forward(a.data(), cs, z_a, split.data(), cs, 1, c, scratch.span());
    EXPECT_EQ(split, spec_ref);
  }

  // Inverse of a random in-range spectrum.
  const auto inv_in = load<std::int32_t>(tag + "inv_in");
  std::vector<std::int32_t> inv(static_cast<std::size_t>(h) * w * cs);
  plan.inverse(inv_in.data(), cs, inv.data(), cs, 0, c, scratch.span());
  EXPECT_EQ(inv, load<std::int32_t>(tag + "inv_out"));

  // The spectral block.
  const auto band = load<std::uint8_t>(tag + "band");
  const auto q_mult = load<std::int32_t>(tag + "q_mult");
  const auto wq = narrow(load<std::int32_t>(tag + "w"));
  const auto bias = load<std::int32_t>(tag + "bias");
  const auto g_mult = load<std::int32_t>(tag + "g_mult");
  ASSERT_EQ(band.size(), static_cast<std::size_t>(h) * (w / 2 + 1));
  ASSERT_EQ(q_mult.size(), 2u * meta[9]);
  ASSERT_EQ(g_mult.size(), 4u * meta[9] * cs);
  SpectralS8Params p;
  p.h = h;
  p.bins = w / 2 + 1;
  p.cin = c;
  p.cout = c;
  p.band = band.data();
  p.q_mult = q_mult.data();
  p.weights = wq.data();
  p.bias = bias.data();
  p.g_mult = g_mult.data();
  p.a_zero_point = z_a;
  p.out_zero_point = meta[5];
  p.out_r_multiplier = meta[6];
  p.out_a_multiplier = meta[7];
  p.out_shift = meta[8];
  std::vector<std::int32_t> g(spec.size());
  std::vector<std::int32_t> r(inv.size());
  std::vector<std::int8_t> out(a.size());
  const std::uint64_t before = panonav::testing::allocation_count();
  spectral_s8_mid_conv(p, spec.data(), cs, g.data(), cs, 0, h / 2);
  spectral_s8_mid_conv(p, spec.data(), cs, g.data(), cs, h / 2, h);
  plan.inverse(g.data(), cs, r.data(), cs, 0, c, scratch.span());
  spectral_s8_output(p, r.data(), cs, a.data(), cs, out.data(), cs, 0, h * w);
  EXPECT_EQ(panonav::testing::allocation_count(), before);
  EXPECT_EQ(g, load<std::int32_t>(tag + "g"));
  EXPECT_EQ(r, load<std::int32_t>(tag + "r"));
  const auto out_ref = narrow(load<std::int32_t>(tag + "out"));
  EXPECT_EQ(out, out_ref);
}

INSTANTIATE_TEST_SUITE_P(Cases, FixedFixture, ::testing::Range(0, kCases));

}  // namespace
}  // namespace panonav::fft
