// SPDX-License-Identifier: Apache-2.0
// Every micro-kernel of every usable ISA against the reference, through the public packed API.
#include "kernels/f32_conv2d_packed.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "base/aligned_buffer.hpp"
#include "base/thread_pool.hpp"
#include "conv2d_test_util.hpp"
#include "kernels/dispatch.hpp"
#include "kernels/f32_conv2d.hpp"

namespace panonav::kernels {
namespace {

using testing::check_output;
using testing::ConvCase;
using testing::ConvData;
using testing::Expected;
using testing::make_shape;

std::vector<const F32Conv2dUkernel*> usable_ukernels() {
  std::vector<const F32Conv2dUkernel*> r;
  for (const F32Conv2dUkernel& k : f32_conv2d_ukernels()) {
    if (isa_usable(k.isa)) r.push_back(&k);
  }
  return r;
}

struct Packed {
  AlignedBuffer buffer;
  PackedConv2d conv;
};

Packed pack_or_die(const ConvCase& c, const ConvData& d, const F32Conv2dUkernel& k) {
  Packed p;
  p.buffer = AlignedBuffer(f32_conv2d_packed_bytes(c.shape, k));
  const Status st = f32_conv2d_pack(d.params(c), k, p.buffer.span(), &p.conv);
  EXPECT_TRUE(st.is_ok()) << st.to_string();
  return p;
}

// Runs every task of `grid` in `order` (a permutation, or empty for ascending) on one thread.
void run_tasks(const PackedConv2d& pk, const Conv2dArgs& args, const F32Conv2dTasks& grid,
               std::vector<int> order = {}) {
  if (order.empty()) {
    for (int t = 0; t < grid.count(); ++t) order.push_back(t);
  }
  std::vector<std::byte> scratch(f32_conv2d_scratch_bytes(pk) + 8);
  for (int t : order) f32_conv2d_run(pk, args, grid, t, scratch.data());
}

// The reference output as the expectation, with the independent magnitude for the tolerance.
Expected reference_expectation(const ConvCase& c, const ConvData& d) {
  ConvData r = d;
  f32_conv2d__scalar(r.params(c), r.args(c), 0, c.shape.out_h);
  Expected e = testing::naive_conv2d(c, d);
  const std::size_t pixels = static_cast<std::size_t>(c.shape.out_h) * c.shape.out_w;
  for (std::size_t p = 0; p < pixels; ++p) {
    for (int co = 0; co < c.shape.cout; ++co) {
      e.value[p * c.shape.cout + co] = r.out[ConvData::kMargin + p * r.out_stride + co];
    }
  }
  return e;
}

// Checks one case on every usable micro-kernel; returns failures.
int check_case(const ConvCase& c, std::uint32_t seed) {
  const ConvData d(c, seed);
  const Expected e = reference_expectation(c, d);
  int failures = 0;
  for (const F32Conv2dUkernel* k : usable_ukernels()) {
    ConvData run = d;
    Packed p = pack_or_die(c, run, *k);
    const Conv2dArgs args = run.args(c);
    const Status st = f32_conv2d_check_args(p.conv, args);
    EXPECT_TRUE(st.is_ok()) << st.to_string();
    run_tasks(p.conv, args, f32_conv2d_tasks(p.conv, 3));
    failures += check_output(c, run, run.out, e, k->name);
  }
  return failures;
}

// Cycles through every activation x residual x accumulate x bias combination.
void set_epilogue(ConvCase& c, int i) {
  c.activation = static_cast<Activation>(i % 3);
  c.residual_mode = static_cast<ResidualMode>((i / 3) % 3);
  c.accumulate = (i / 9) % 2 == 1;
  c.bias = (i / 18) % 2 == 0;
  c.residual_scale = (i % 2 == 0) ? 1.0f : -0.5f;
}

struct Geometry {
  int k, stride, pad;
  Padding padding;
};

// Remainders in every direction: cout around the vector and tile widths, cin that do not fill
// a vector, widths that leave partial tiles, every kernel size and both paddings.
TEST(F32Conv2d, RemaindersKernelsStridesPaddings) {
  const Geometry geometries[] = {
      {1, 1, 0, Padding::kZero},     {1, 2, 0, Padding::kZero},     {3, 1, 1, Padding::kZero},
      {3, 1, 1, Padding::kCircular}, {3, 2, 1, Padding::kCircular}, {7, 2, 3, Padding::kZero},
  };
  int i = 0;
  int failures = 0;
  for (const Geometry& g : geometries) {
    for (const int w : {1, 5, 13}) {
      for (const int cout : {1, 3, 14, 17, 33, 65}) {
        for (const int cin : {1, 3, 7, 64}) {
          ConvCase c;
          c.shape = make_shape(3, w, cin, cout, g.k, g.stride, g.pad, g.padding);
          set_epilogue(c, i);
          c.in_extra = static_cast<std::size_t>(i % 3);
          c.out_extra = static_cast<std::size_t>((i / 2) % 3);
          c.res_extra = static_cast<std::size_t>((i / 5) % 2);
          failures += check_case(c, 1000 + i);
          ++i;
          if (failures > 20) GTEST_FAIL() << "stopping after " << failures << " failures";
        }
      }
    }
  }
}

TEST(F32Conv2d, EveryEpilogueWithSlices) {
  int failures = 0;
  for (int i = 0; i < 36; ++i) {
    ConvCase c;
    c.shape = make_shape(6, 9, 19, 40, 3, 1, 1, i % 2 ? Padding::kZero : Padding::kCircular);
    set_epilogue(c, i);
    c.in_extra = 13;
    c.out_extra = 7;
    c.res_extra = 5;
    failures += check_case(c, 5000 + i);
  }
  EXPECT_EQ(failures, 0);
}

// Reductions long enough to be split into chunks (partial sums stored and reloaded), with and
// without accumulate and a residual, so the first/middle/last chunk paths all run.
TEST(F32Conv2d, ChunkedReductions) {
  struct Big {
    int h, w, cin, cout, k, stride, pad;
  };
  const Big bigs[] = {{2, 3, 600, 70, 1, 1, 0}, {4, 4, 150, 64, 3, 1, 1}, {5, 4, 40, 18, 7, 2, 3}};
  int i = 0;
  for (const Big& b : bigs) {
    for (int e : {0, 13, 22, 35}) {
      ConvCase c;
      c.shape = make_shape(b.h, b.w, b.cin, b.cout, b.k, b.stride, b.pad, Padding::kCircular);
      set_epilogue(c, e);
      c.out_extra = 3;
      EXPECT_EQ(check_case(c, 7000 + i++), 0);
    }
  }
}

// A zero pad larger than the kernel leaves whole tiles with no input at all (bias only).
TEST(F32Conv2d, TilesEntirelyInPadding) {
  ConvCase c;
  c.shape = make_shape(2, 2, 5, 20, 3, 1, 3, Padding::kZero);
  c.activation = Activation::kPrelu;
  EXPECT_EQ(check_case(c, 9000), 0);
  c.shape = make_shape(2, 3, 4, 9, 3, 1, 4, Padding::kCircular);
  EXPECT_EQ(check_case(c, 9001), 0);
}

// Bits must not depend on the task grid, the order tasks run in, or which thread runs them.
TEST(F32Conv2d, IdenticalBitsForAnyTaskGridAndOrder) {
  const ConvCase cases[] = {
      [] {
        ConvCase c;
        c.shape = make_shape(9, 14, 64, 130, 3, 1, 1, Padding::kZero);
        c.activation = Activation::kPrelu;
        c.residual_mode = ResidualMode::kBeforeActivation;
        return c;
      }(),
      [] {
        ConvCase c;
        c.shape = make_shape(4, 6, 700, 40, 1, 1, 0, Padding::kZero);
        c.accumulate = true;
        c.out_extra = 5;
        return c;
      }(),
  };
  ThreadPool pool(3);
  std::mt19937 rng(42);
  for (const ConvCase& c : cases) {
    const ConvData d(c, 77);
    for (const F32Conv2dUkernel* k : usable_ukernels()) {
      ConvData base = d;
      Packed p = pack_or_die(c, base, *k);
      run_tasks(p.conv, base.args(c), F32Conv2dTasks{});
      std::vector<F32Conv2dTasks> grids = {f32_conv2d_tasks(p.conv, 2),
                                           f32_conv2d_tasks(p.conv, 7),
                                           {p.conv.tiles, p.conv.blocks},
                                           {std::min(3, p.conv.tiles), 1},
                                           {1, p.conv.blocks}};
      for (const F32Conv2dTasks& g : grids) {
        ConvData run = d;
        std::vector<int> order(g.count());
        for (int t = 0; t < g.count(); ++t) order[t] = t;
        std::shuffle(order.begin(), order.end(), rng);
        run_tasks(p.conv, run.args(c), g, order);
        EXPECT_EQ(std::memcmp(run.out.data(), base.out.data(), base.out.size() * sizeof(float)), 0)
            << k->name << " grid " << g.tile_groups << "x" << g.block_groups;

        ConvData threaded = d;
        const Conv2dArgs args = threaded.args(c);
        const std::size_t sb = f32_conv2d_scratch_bytes(p.conv);
        std::vector<std::byte> scratch(sb * pool.threads() + 8);
        pool.run(g.count(), [&](int t, int w) {
          f32_conv2d_run(p.conv, args, g, t, scratch.data() + sb * w);
        });
        EXPECT_EQ(
            std::memcmp(threaded.out.data(), base.out.data(), base.out.size() * sizeof(float)), 0)
            << k->name << " threaded grid " << g.tile_groups << "x" << g.block_groups;
      }
    }
  }
}

// A dense input lets uniform tiles read a whole kernel row as one run; a channel slice of a
// wider tensor cannot. Same products in the same order, so the bits must match exactly.
TEST(F32Conv2d, DenseAndSlicedInputsGiveIdenticalBits) {
  for (const int cin : {3, 16}) {
    ConvCase dense;
    dense.shape = make_shape(9, 20, cin, 20, 3, 1, 1, Padding::kCircular);
    dense.activation = Activation::kRelu;
    ConvCase sliced = dense;
    sliced.in_extra = 5;
    for (const F32Conv2dUkernel* k : usable_ukernels()) {
      ConvData a(dense, 11), b(sliced, 11);  // same seed: same values in the real channels
      Packed pa = pack_or_die(dense, a, *k), pb = pack_or_die(sliced, b, *k);
      run_tasks(pa.conv, a.args(dense), F32Conv2dTasks{});
      run_tasks(pb.conv, b.args(sliced), F32Conv2dTasks{});
      EXPECT_EQ(std::memcmp(a.out.data(), b.out.data(), a.out.size() * sizeof(float)), 0)
          << k->name << " cin " << cin;
    }
  }
}

TEST(F32Conv2d, TaskGridsBalanceTinyAndHugeLayers) {
  const Conv2dShape tiny = make_shape(8, 16, 2048, 2048, 1, 1, 0, Padding::kZero);
  const Conv2dShape huge = make_shape(256, 512, 16, 16, 3, 1, 1, Padding::kCircular);
  for (Isa isa : usable_isas()) {
    for (const Conv2dShape& s : {tiny, huge}) {
      const F32Conv2dUkernel* k = f32_conv2d_choose(s, isa);
      ASSERT_NE(k, nullptr);
      PackedConv2d pk;  // the grid needs only the counts, not packed weights
      pk.shape = s;
      pk.ukernel = k;
      pk.blocks = (s.cout + k->nr - 1) / k->nr;
      pk.tiles = (s.out_h * s.out_w + k->mr - 1) / k->mr;
      EXPECT_EQ(f32_conv2d_tasks(pk, 1).count(), 1);
      for (int threads : {2, 4}) {
        const F32Conv2dTasks g = f32_conv2d_tasks(pk, threads);
        EXPECT_GE(g.count(), 4 * threads) << isa_name(isa);
        EXPECT_LE(g.tile_groups, pk.tiles);
        EXPECT_LE(g.block_groups, pk.blocks);
      }
    }
  }
}

TEST(F32Conv2d, ChoosesAKernelForEveryUsableIsa) {
  for (Isa isa : usable_isas()) {
    for (int cout : {1, 14, 16, 32, 48, 64, 128, 1024}) {
      const F32Conv2dUkernel* k =
          f32_conv2d_choose(make_shape(8, 16, 32, cout, 3, 1, 1, Padding::kZero), isa);
      ASSERT_NE(k, nullptr) << isa_name(isa);
      EXPECT_EQ(k->isa, isa);
    }
  }
}

TEST(F32Conv2d, PackRefusesBadInput) {
  ConvCase c;
  c.shape = make_shape(4, 4, 3, 5, 3, 1, 1, Padding::kZero);
  const ConvData d(c, 1);
  const F32Conv2dUkernel& k = *f32_conv2d_choose(c.shape, Isa::kScalar);
  AlignedBuffer buf(f32_conv2d_packed_bytes(c.shape, k) + 64);
  PackedConv2d pk;

  Conv2dParams bad_shape = d.params(c);
  bad_shape.shape.out_w = 5;
  EXPECT_EQ(f32_conv2d_pack(bad_shape, k, buf.span(), &pk).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(f32_conv2d_packed_bytes(bad_shape.shape, k), 0u);

  Conv2dParams no_slopes = d.params(c);
  no_slopes.activation = Activation::kPrelu;
  EXPECT_EQ(f32_conv2d_pack(no_slopes, k, buf.span(), &pk).code(), StatusCode::kInvalidArgument);

  const std::size_t need = f32_conv2d_packed_bytes(c.shape, k);
  EXPECT_EQ(f32_conv2d_pack(d.params(c), k, buf.span().first(need - 1), &pk).code(),
            StatusCode::kResourceExhausted);
  EXPECT_EQ(f32_conv2d_pack(d.params(c), k, buf.span().subspan(4, need), &pk).code(),
            StatusCode::kInvalidArgument);
  EXPECT_TRUE(f32_conv2d_pack(d.params(c), k, buf.span(), &pk).is_ok());

  for (const F32Conv2dUkernel& other : f32_conv2d_ukernels()) {
    if (isa_usable(other.isa)) continue;
    EXPECT_EQ(f32_conv2d_pack(d.params(c), other, buf.span(), &pk).code(), StatusCode::kUnsupported)
        << other.name;
  }
}

TEST(F32Conv2d, CheckArgsRefusesBadBindings) {
  ConvCase c;
  c.shape = make_shape(4, 4, 8, 8, 3, 1, 1, Padding::kZero);
  c.residual_mode = ResidualMode::kAfterActivation;
  ConvData d(c, 2);
  const F32Conv2dUkernel& k = *f32_conv2d_choose(c.shape, best_isa());
  Packed p = pack_or_die(c, d, k);
  EXPECT_TRUE(f32_conv2d_check_args(p.conv, d.args(c)).is_ok());

  Conv2dArgs narrow = d.args(c);
  narrow.in_pixel_stride = 7;
  EXPECT_FALSE(f32_conv2d_check_args(p.conv, narrow).is_ok());
  Conv2dArgs no_res = d.args(c);
  no_res.residual = nullptr;
  EXPECT_FALSE(f32_conv2d_check_args(p.conv, no_res).is_ok());

  // In place is refused; disjoint channel slices of one tensor are fine.
  std::vector<float> shared(16 * 16, 0.0f);
  Conv2dArgs alias = d.args(c);
  alias.in = shared.data();
  alias.in_pixel_stride = 16;
  alias.out = shared.data();
  alias.out_pixel_stride = 16;
  EXPECT_FALSE(f32_conv2d_check_args(p.conv, alias).is_ok());
  alias.out = shared.data() + 8;
  EXPECT_TRUE(f32_conv2d_check_args(p.conv, alias).is_ok());
  alias.out = shared.data() + 4;
  EXPECT_FALSE(f32_conv2d_check_args(p.conv, alias).is_ok());
}

}  // namespace
}  // namespace panonav::kernels
