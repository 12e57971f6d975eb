// SPDX-License-Identifier: Apache-2.0
// FixedRfft2Plan against the double-precision DFTs of dft_reference.hpp, with the worst-case
// error bounds that follow from the scaling analysis in fixed_rfft2.hpp; the round trip;
// worst-case inputs (full-scale constants, impulses, alternating signs, full-scale spectra);
// the rounding rule; plan validation; zero heap allocations per transform.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdint>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "base/aligned_buffer.hpp"
#include "common/alloc_counter.hpp"
#include "dft_reference.hpp"
#include "spectral_study/fixed_rfft2.hpp"
#include "kernels/dispatch.hpp"
#include "kernels/s8_requant.hpp"

namespace panonav::fft {
namespace {

using testing::cd;

struct Size {
  int h;
  int w;
};

const std::vector<Size> kSizes = {{1, 2},   {1, 4},    {2, 2},    {1, 64}, {4, 8},
                                  {8, 16},  {16, 32},  {32, 64},  {64, 2}, {16, 4},
                                  {2, 128}, {64, 128}, {128, 256}};

struct Plan {
  AlignedBuffer storage;
  FixedRfft2Plan plan;
};

Plan make_plan(int h, int w) {
  Plan p{AlignedBuffer(FixedRfft2Plan::persistent_bytes(h, w)), FixedRfft2Plan()};
  const Status s = p.plan.init(h, w, p.storage.span());
  EXPECT_TRUE(s.is_ok()) << s.to_string();
  return p;
}

std::vector<int> radices(int n) {
  std::vector<int> r;
  while (n > 1) {
    r.push_back(n % 4 == 0 ? 4 : 2);
    n /= r.back();
  }
  return r;
}

// Error one rounding step can add to a complex element: 1/2 per component (sqrt(2)/2 in
// magnitude) plus the Q30 twiddle's error, |w_q - w| <= sqrt(2) 2^-31, times a value of at most
// 2^30.5 (0.71). 1.5 covers both.
constexpr double kStepError = 1.5;

// Worst-case error (magnitude, in spectrum steps) of an unscaled n-point stage chain: an error
// made at stage s passes through the later stages, whose L-infinity gain is the product of
// their radices.
double chain_error_unscaled(int n) {
  const std::vector<int> r = radices(n);
  double e = 0.0;
  for (std::size_t s = 0; s < r.size(); ++s) {
    double gain = 1.0;
    for (std::size_t t = s + 1; t < r.size(); ++t) gain *= r[t];
    e += kStepError * gain;
  }
  return e;
}

// Forward: row chain (W/2 points), the split (gain 2 on row errors, one rounding of its own),
// then the column chain whose gain H applies to everything before it.
double forward_bound(int h, int w) {
  const double rows = 2.0 * chain_error_unscaled(w / 2) + kStepError;
  return h * rows + chain_error_unscaled(h);
}

// Inverse: every stage divides by its radix (L-infinity gain <= 1), so each stage adds at most
// one step error; the split doubles what the columns left and adds its own.
double inverse_bound(int h, int w) {
  return 2.0 * kStepError * radices(h).size() + kStepError + kStepError * radices(w / 2).size();
}

std::vector<std::int32_t> run_forward(const Plan& p, const std::vector<std::int8_t>& q, int c,
                                      std::int32_t z) {
  const int h = p.plan.height();
  const int wf2 = p.plan.spectrum_width();
  std::vector<std::int32_t> out(static_cast<std::size_t>(h) * wf2 * c);
  AlignedBuffer scratch(FixedRfft2Plan::scratch_bytes(h, p.plan.width(), c));
  p.plan.forward(q.data(), static_cast<std::size_t>(c), z, out.data(), static_cast<std::size_t>(c),
                 0, c, scratch.span());
  return out;
}

std::vector<std::int32_t> run_inverse(const Plan& p, const std::vector<std::int32_t>& g, int c) {
  const int h = p.plan.height();
  const int w = p.plan.width();
  std::vector<std::int32_t> out(static_cast<std::size_t>(h) * w * c);
  AlignedBuffer scratch(FixedRfft2Plan::scratch_bytes(h, w, c));
  p.plan.inverse(g.data(), static_cast<std::size_t>(c), out.data(), static_cast<std::size_t>(c), 0,
                 c, scratch.span());
  return out;
}

// Max |error| (complex magnitude, in steps of 2^-F input steps) of channel ch of the
// fixed-point spectrum against the double DFT of (q - z).
double forward_error(const Plan& p, const std::vector<std::int8_t>& q, int c, std::int32_t z,
                     const std::vector<std::int32_t>& spec, int ch) {
  const int h = p.plan.height(), w = p.plan.width(), wf = w / 2 + 1;
  std::vector<double> x(static_cast<std::size_t>(h) * w);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = q[i * c + ch] - z;
  const std::vector<cd> ref = testing::reference_rfft2(x, h, w);
  const double one = std::ldexp(1.0, p.plan.frac_bits());
  double err = 0.0;
  for (int y = 0; y < h; ++y) {
    for (int k = 0; k < wf; ++k) {
      const std::size_t px = static_cast<std::size_t>(y) * 2 * wf;
      const cd got(spec[(px + k) * c + ch], spec[(px + wf + k) * c + ch]);
      err = std::max(err, std::abs(got - ref[static_cast<std::size_t>(y) * wf + k] * one));
    }
  }
  return err;
}

double inverse_error(const Plan& p, const std::vector<std::int32_t>& g, int c,
                     const std::vector<std::int32_t>& r, int ch) {
  const int h = p.plan.height(), w = p.plan.width(), wf = w / 2 + 1;
  std::vector<cd> y(static_cast<std::size_t>(h) * wf);
  for (int k1 = 0; k1 < h; ++k1) {
    for (int k = 0; k < wf; ++k) {
      const std::size_t px = static_cast<std::size_t>(k1) * 2 * wf;
      y[static_cast<std::size_t>(k1) * wf + k] =
          cd(g[(px + k) * c + ch], g[(px + wf + k) * c + ch]);
    }
  }
  const std::vector<double> ref = testing::reference_irfft2(y, h, w);
  double err = 0.0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    err = std::max(err, std::abs(r[i * c + ch] - ref[i]));
  }
  return err;
}

std::string label(Size s) {
  return std::to_string(s.h) + "x" + std::to_string(s.w);
}

TEST(FixedRfft2, RoundingIsHalfAwayFromZeroAsTheInt8Kernels) {
  std::mt19937_64 rng(3);
  for (int n = 1; n <= 62; ++n) {
    const std::int64_t half = std::int64_t{1} << (n - 1);
    // |p| < 2^62 is the contract: 3 * 2^(n-1) only while it stays inside it.
    const std::int64_t three = n <= 61 ? 3 * half : half;
    for (std::int64_t p : {half, -half, three, -three, half - 1, 1 - half, std::int64_t{0}}) {
      EXPECT_EQ(detail::fixed_round_shift(p, n), kernels::s8_rounding_rshift(p, n))
          << p << " " << n;
    }
    for (int i = 0; i < 200; ++i) {
      const std::int64_t p = static_cast<std::int64_t>(rng() >> 3) * ((i & 1) ? -1 : 1);
      EXPECT_EQ(detail::fixed_round_shift(p, n), kernels::s8_rounding_rshift(p, n));
    }
  }
  EXPECT_EQ(detail::fixed_round_shift(5, 1), 3);    // 2.5 -> 3
  EXPECT_EQ(detail::fixed_round_shift(-5, 1), -3);  // -2.5 -> -3
}

TEST(FixedRfft2, TwiddlesAreQ30AndExactAtQuarterTurns) {
  std::int32_t re = 0, im = 0;
  detail::fixed_unit_root(0, 8, re, im);
  EXPECT_EQ(re, 1 << 30);
  EXPECT_EQ(im, 0);
  detail::fixed_unit_root(2, 8, re, im);
  EXPECT_EQ(re, 0);
  EXPECT_EQ(im, -(1 << 30));
  detail::fixed_unit_root(4, 8, re, im);
  EXPECT_EQ(re, -(1 << 30));
  detail::fixed_unit_root(1, 8, re, im);
  EXPECT_EQ(re, 759250125);  // round(2^30 / sqrt 2)
  EXPECT_EQ(im, -759250125);
  for (int n : {16, 64, 512}) {
    for (int k = 0; k < n; ++k) {
      detail::fixed_unit_root(k, n, re, im);
      const double a = -2.0 * 3.141592653589793238462643 * k / n;
      EXPECT_LE(std::abs(re - std::cos(a) * (1 << 30)), 0.5);
      EXPECT_LE(std::abs(im - std::sin(a) * (1 << 30)), 0.5);
    }
  }
}

TEST(FixedRfft2, PlanRejectsUnsupportedSizes) {
  for (Size s : std::vector<Size>{{3, 8}, {4, 6}, {4, 1}, {0, 8}, {8, 0}, {2048, 4096}}) {
    EXPECT_EQ(FixedRfft2Plan::persistent_bytes(s.h, s.w), 0u) << label(s);
    AlignedBuffer storage(4096);
    FixedRfft2Plan plan;
    EXPECT_FALSE(plan.init(s.h, s.w, storage.span()).is_ok()) << label(s);
  }
  EXPECT_EQ(FixedRfft2Plan::frac_bits_for(128, 256), 7);  // 2^15 * 255 * 2^7 <= 2^30 < * 2^8
  EXPECT_EQ(FixedRfft2Plan::frac_bits_for(256, 512), 5);
  EXPECT_EQ(FixedRfft2Plan::frac_bits_for(4, 8), 17);
  AlignedBuffer small(FixedRfft2Plan::persistent_bytes(8, 16) - 1);
  FixedRfft2Plan plan;
  EXPECT_FALSE(plan.init(8, 16, small.span()).is_ok());
}

TEST(FixedRfft2, ForwardMatchesTheDftWithinTheBound) {
  std::mt19937 rng(11);
  for (Size s : kSizes) {
    const int c = s.h * s.w >= 8192 ? 1 : 3;
    Plan p = make_plan(s.h, s.w);
    std::uniform_int_distribution<int> u(-128, 127);
    std::vector<std::int8_t> q(static_cast<std::size_t>(s.h) * s.w * c);
    for (auto& v : q) v = static_cast<std::int8_t>(u(rng));
    const std::int32_t z = u(rng);
    const auto spec = run_forward(p, q, c, z);
    const double bound = forward_bound(s.h, s.w);
    for (int ch = 0; ch < c; ++ch) {
      const double err = forward_error(p, q, c, z, spec, ch);
      EXPECT_LE(err, bound) << label(s) << " ch " << ch;
      // In input steps the error is far below one: 2^-F of the bound.
      EXPECT_LT(std::ldexp(err, -p.plan.frac_bits()), 1.0) << label(s);
    }
  }
}

TEST(FixedRfft2, ForwardOnWorstCaseInputsStaysExactWithinTheBound) {
  for (Size s : kSizes) {
    const int c = 6;
    Plan p = make_plan(s.h, s.w);
    const std::size_t px = static_cast<std::size_t>(s.h) * s.w;
    // Channels: all +127 at z = -128 (x = +255), all -128 at z = 127 (x = -255), impulse,
    // alternating +-255 on both axes (Nyquist), +255 impulse grid, DC of a constant 1.
    std::vector<std::int8_t> q(px * c);
    for (std::size_t i = 0; i < px; ++i) {
      const int y = static_cast<int>(i) / s.w, x = static_cast<int>(i) % s.w;
      q[i * c + 0] = 127;
      q[i * c + 1] = -128;
      q[i * c + 2] = i == 0 ? 127 : -128;
      q[i * c + 3] = ((x + y) % 2 == 0) ? 127 : -128;
      q[i * c + 4] = (x % 2 == 0 && y % 2 == 0) ? 127 : -128;
      q[i * c + 5] = -127;
    }
    for (std::int32_t z : {-128, 127}) {
      const auto spec = run_forward(p, q, c, z);
      for (int ch = 0; ch < c; ++ch) {
        EXPECT_LE(forward_error(p, q, c, z, spec, ch), forward_bound(s.h, s.w))
            << label(s) << " ch " << ch << " z " << z;
      }
      // The full-scale constant's DC is exactly 255 H W 2^F (every twiddle it meets is 1).
      const std::int64_t dc = std::int64_t{255} * s.h * s.w << p.plan.frac_bits();
      EXPECT_EQ(spec[0], z == -128 ? dc : 0) << label(s);
      EXPECT_LE(dc, std::int64_t{1} << 30);
    }
  }
}

TEST(FixedRfft2, InverseMatchesTheReferenceWithinTheBound) {
  std::mt19937 rng(12);
  const std::int32_t lim = FixedRfft2Plan::kInverseLimit;
  for (Size s : kSizes) {
    const int c = s.h * s.w >= 8192 ? 1 : 3;
    Plan p = make_plan(s.h, s.w);
    std::uniform_int_distribution<std::int32_t> u(-lim, lim);
    std::vector<std::int32_t> g(static_cast<std::size_t>(s.h) * p.plan.spectrum_width() * c);
    for (auto& v : g) v = u(rng);
    const auto r = run_inverse(p, g, c);
    for (int ch = 0; ch < c; ++ch) {
      EXPECT_LE(inverse_error(p, g, c, r, ch), inverse_bound(s.h, s.w)) << label(s);
    }
  }
}

TEST(FixedRfft2, InverseOnFullScaleSpectraStaysWithinTheBound) {
  const std::int32_t lim = FixedRfft2Plan::kInverseLimit;
  for (Size s : kSizes) {
    const int c = 4;
    Plan p = make_plan(s.h, s.w);
    const int wf = s.w / 2 + 1;
    std::vector<std::int32_t> g(static_cast<std::size_t>(s.h) * 2 * wf * c);
    for (int y = 0; y < s.h; ++y) {
      for (int x = 0; x < 2 * wf; ++x) {
        const std::size_t at = (static_cast<std::size_t>(y) * 2 * wf + x) * c;
        g[at + 0] = lim;                                   // every component +max
        g[at + 1] = -lim;                                  // every component -max
        g[at + 2] = x < wf ? lim : -lim;                   // re +max, im -max
        g[at + 3] = ((x % wf + y) % 2 == 0) ? lim : -lim;  // alternating
      }
    }
    const auto r = run_inverse(p, g, c);
    for (int ch = 0; ch < c; ++ch) {
      EXPECT_LE(inverse_error(p, g, c, r, ch), inverse_bound(s.h, s.w)) << label(s) << " " << ch;
    }
  }
}

// inverse(forward(x) / 8) recovers (q - z) * 2^(F-3) to well within one input step, so
// rounding it recovers the int8 input exactly.
TEST(FixedRfft2, RoundTripRecoversTheInputExactly) {
  std::mt19937 rng(13);
  for (Size s : kSizes) {
    const int c = 2;
    Plan p = make_plan(s.h, s.w);
    std::uniform_int_distribution<int> u(-128, 127);
    std::vector<std::int8_t> q(static_cast<std::size_t>(s.h) * s.w * c);
    for (auto& v : q) v = static_cast<std::int8_t>(u(rng));
    const std::int32_t z = u(rng);
    auto spec = run_forward(p, q, c, z);
    for (auto& v : spec) v = static_cast<std::int32_t>(detail::fixed_round_shift(v, 3));
    const auto r = run_inverse(p, spec, c);
    const int f = p.plan.frac_bits() - 3;
    ASSERT_GE(f, 2) << label(s);
    double worst = 0.0;
    for (std::size_t i = 0; i < q.size(); ++i) {
      const double back = std::ldexp(static_cast<double>(r[i]), -f);
      worst = std::max(worst, std::abs(back - (q[i] - z)));
      EXPECT_EQ(std::lround(back), q[i] - z) << label(s) << " at " << i;
    }
    EXPECT_LT(worst, 0.25) << label(s);
  }
}

TEST(FixedRfft2, ChannelSlicesAndBlocksGiveTheSameBits) {
  // 70 channels: a full 64-lane block and a ragged one; a slice [5, 70) of a wider tensor.
  const int h = 8, w = 16, ctot = 72;
  Plan p = make_plan(h, w);
  std::mt19937 rng(14);
  std::uniform_int_distribution<int> u(-128, 127);
  std::vector<std::int8_t> q(static_cast<std::size_t>(h) * w * ctot);
  for (auto& v : q) v = static_cast<std::int8_t>(u(rng));
  const auto whole = run_forward(p, q, ctot, 3);
  const int wf2 = p.plan.spectrum_width();
  std::vector<std::int32_t> part(static_cast<std::size_t>(h) * wf2 * ctot, 0x5a5a5a5a);
  AlignedBuffer scratch(FixedRfft2Plan::scratch_bytes(h, w, 65));
  p.plan.forward(q.data(), ctot, 3, part.data(), ctot, 5, 70, scratch.span());
  for (std::size_t px = 0; px < static_cast<std::size_t>(h) * wf2; ++px) {
    for (int ch = 0; ch < ctot; ++ch) {
      const std::int32_t v = part[px * ctot + ch];
      if (ch >= 5 && ch < 70) {
        EXPECT_EQ(v, whole[px * ctot + ch]);
      } else {
        EXPECT_EQ(v, 0x5a5a5a5a);  // nothing outside the slice is written
      }
    }
  }
}

// init() takes its stage loops from kernels::selected_isa() (PANONAV_ISA), like the engine's
// kernels; every ISA this CPU runs, scalar included, gives the same bits both ways.
TEST(FixedRfft2, EveryIsaGivesTheSameBits) {
  const int h = 16, w = 32, c = 70;
  std::mt19937 rng(15);
  std::uniform_int_distribution<int> u(-128, 127);
  std::vector<std::int8_t> q(static_cast<std::size_t>(h) * w * c);
  for (auto& v : q) v = static_cast<std::int8_t>(u(rng));
  const char* old = std::getenv("PANONAV_ISA");
  const std::string saved = old != nullptr ? old : "";
  setenv("PANONAV_ISA", "scalar", 1);
  const Plan reference = make_plan(h, w);
  const auto want_spec = run_forward(reference, q, c, -7);
  std::vector<std::int32_t> halved = want_spec;
  for (auto& v : halved) v /= 8;
  const auto want_back = run_inverse(reference, halved, c);
  for (kernels::Isa isa : kernels::usable_isas()) {
    SCOPED_TRACE(kernels::isa_name(isa));
    setenv("PANONAV_ISA", kernels::isa_name(isa), 1);
    const Plan p = make_plan(h, w);
    EXPECT_EQ(run_forward(p, q, c, -7), want_spec);
    EXPECT_EQ(run_inverse(p, halved, c), want_back);
  }
  if (old != nullptr) {
    setenv("PANONAV_ISA", saved.c_str(), 1);
  } else {
    unsetenv("PANONAV_ISA");
  }
}

TEST(FixedRfft2, TransformsAllocateNothing) {
  const int h = 32, w = 64, c = 4;
  Plan p = make_plan(h, w);
  std::vector<std::int8_t> q(static_cast<std::size_t>(h) * w * c, 7);
  std::vector<std::int32_t> spec(static_cast<std::size_t>(h) * p.plan.spectrum_width() * c);
  std::vector<std::int32_t> r(static_cast<std::size_t>(h) * w * c);
  AlignedBuffer scratch(FixedRfft2Plan::scratch_bytes(h, w, c));
  const std::uint64_t before = panonav::testing::allocation_count();
  for (int i = 0; i < 3; ++i) {
    p.plan.forward(q.data(), c, -3, spec.data(), c, 0, c, scratch.span());
    for (auto& v : spec) v >>= 3;
    p.plan.inverse(spec.data(), c, r.data(), c, 0, c, scratch.span());
  }
  EXPECT_EQ(panonav::testing::allocation_count(), before);
}

}  // namespace
}  // namespace panonav::fft
