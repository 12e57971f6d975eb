// SPDX-License-Identifier: Apache-2.0
// Every int8 micro-kernel this CPU can run against the reference, bit for bit, through the
// public packed API: shapes with remainders everywhere, every kernel size, stride and padding,
// zero points, activations, channel slices, task grids and thread counts, and the extremes.
#include "kernels/s8_conv2d_packed.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "base/aligned_buffer.hpp"
#include "base/thread_pool.hpp"
#include "kernels/dispatch.hpp"
#include "kernels/s8_conv2d.hpp"
#include "s8_test_util.hpp"

namespace panonav::kernels {
namespace {

using testing::s8_shape;
using testing::S8Case;
using testing::S8Data;

std::vector<const S8Conv2dUkernel*> usable_ukernels() {
  std::vector<const S8Conv2dUkernel*> r;
  for (const S8Conv2dUkernel& k : s8_conv2d_ukernels()) {
    if (s8_conv2d_ukernel_usable(k)) r.push_back(&k);
  }
  return r;
}

struct Packed {
  AlignedBuffer buffer;
  PackedS8Conv2d conv;
};

Packed pack_or_die(const S8Case& c, const S8Data& d, const S8Conv2dUkernel& k) {
  Packed p;
  p.buffer = AlignedBuffer(s8_conv2d_packed_bytes(c.shape, k));
  const Status st = s8_conv2d_pack(d.params(c), k, p.buffer.span(), &p.conv);
  EXPECT_TRUE(st.is_ok()) << k.name << ": " << st.to_string();
  return p;
}

// Runs the convolution on `threads` threads of a pool (tasks handed out dynamically).
void run_pool(const PackedS8Conv2d& pk, const S8Conv2dArgs& args, int threads) {
  ThreadPool pool(threads);
  const S8Conv2dTasks tasks = s8_conv2d_tasks(pk, threads);
  const std::size_t sb = s8_conv2d_scratch_bytes(pk);
  std::vector<std::vector<std::byte>> scratch(threads, std::vector<std::byte>(sb + 8));
  pool.run(tasks.count(),
           [&](int t, int w) { s8_conv2d_run(pk, args, tasks, t, scratch[w].data()); });
}

// The case on every usable micro-kernel and `threads`; returns failures.
int check_case(const S8Case& c, std::uint32_t seed, int threads = 2) {
  S8Data ref(c, seed);
  s8_conv2d__scalar(ref.params(c), ref.args(), 0, c.shape.out_h);
  std::vector<std::int8_t> want(static_cast<std::size_t>(c.shape.out_h) * c.shape.out_w *
                                c.shape.cout);
  for (std::size_t p = 0; p < want.size() / c.shape.cout; ++p) {
    for (int co = 0; co < c.shape.cout; ++co) {
      want[p * c.shape.cout + co] = ref.out[S8Data::kMargin + p * ref.out_stride + co];
    }
  }
  int failures = 0;
  for (const S8Conv2dUkernel* k : usable_ukernels()) {
    S8Data d(c, seed);
    Packed p = pack_or_die(c, d, *k);
    const S8Conv2dArgs args = d.args();
    const Status st = s8_conv2d_check_args(p.conv, args);
    EXPECT_TRUE(st.is_ok()) << st.to_string();
    run_pool(p.conv, args, threads);
    failures += testing::check_s8_output(c, d, d.out, want,
                                         std::string(k->name) + " x" + std::to_string(threads));
  }
  return failures;
}

struct Geometry {
  int k, stride, pad;
  Padding padding;
};

TEST(S8Conv2d, RemaindersKernelsStridesPaddings) {
  const Geometry geometries[] = {
      {1, 1, 0, Padding::kZero},     {1, 2, 0, Padding::kZero},     {3, 1, 1, Padding::kZero},
      {3, 1, 1, Padding::kCircular}, {3, 2, 1, Padding::kCircular}, {3, 2, 1, Padding::kZero},
      {7, 2, 3, Padding::kZero},     {7, 1, 3, Padding::kCircular},
  };
  int i = 0, failures = 0;
  for (const Geometry& g : geometries) {
    for (const int w : {1, 6, 13}) {
      for (const int cout : {1, 5, 16, 17, 33, 70}) {
        for (const int cin : {1, 3, 6, 64}) {
          S8Case c;
          c.shape = s8_shape(3 + i % 2, w, cin, cout, g.k, g.stride, g.pad, g.padding);
          c.activation = static_cast<Activation>(i % 3);
          c.in_zp = (i * 59) % 256 - 128;
          c.out_zp = (i * 31) % 256 - 128;
          c.bias = i % 5 != 0;
          c.in_extra = static_cast<std::size_t>(i % 3);
          c.out_extra = static_cast<std::size_t>((i / 3) % 3);
          if (i % 7 == 3) {
            c.qmin = -100;
            c.qmax = 90;
          }
          failures += check_case(c, 2000 + i, 1 + i % 3);
          ++i;
          if (failures > 20) GTEST_FAIL() << "stopping after " << failures << " failures";
        }
      }
    }
  }
  EXPECT_EQ(failures, 0);
}

// FreDSNet-like layers (reduced spatially): long reductions, wide outputs, the stem.
TEST(S8Conv2d, LayerShapes) {
  const S8Case cases[] = {
      [] {
        S8Case c;
        c.shape = s8_shape(6, 10, 128, 128, 3, 1, 1, Padding::kZero);
        c.activation = Activation::kPrelu;
        c.in_zp = -7;
        c.out_zp = 12;
        return c;
      }(),
      [] {
        S8Case c;
        c.shape = s8_shape(4, 8, 512, 256, 1, 1, 0, Padding::kZero);
        c.activation = Activation::kRelu;
        c.in_zp = -128;
        c.out_zp = -128;
        return c;
      }(),
      [] {
        S8Case c;
        c.shape = s8_shape(16, 24, 3, 64, 7, 2, 3, Padding::kZero);
        c.activation = Activation::kRelu;
        c.in_zp = 3;
        return c;
      }(),
      [] {
        S8Case c;
        c.shape = s8_shape(9, 16, 128, 14, 3, 1, 1, Padding::kCircular);
        c.activation = Activation::kRelu;
        c.in_zp = -128;
        c.out_zp = -128;
        return c;
      }(),
      [] {
        S8Case c;
        c.shape = s8_shape(4, 4, 1024, 96, 3, 1, 1, Padding::kZero);
        c.activation = Activation::kPrelu;
        c.in_zp = 100;
        c.out_zp = -50;
        return c;
      }(),
  };
  int i = 0;
  for (const S8Case& c : cases) EXPECT_EQ(check_case(c, 3000 + i++), 0);
}

// The extremes: all weights and inputs at +127 or -128 (largest sums, every output
// saturating, zero points at both ends), and a reduction long enough that the folded
// zero-point correction wraps int32 while the true sums still fit.
TEST(S8Conv2d, SaturationEdgeCases) {
  int i = 0, failures = 0;
  for (const int fill : {1, 2, 3}) {
    for (const std::int32_t zp : {-128, 127, 0}) {
      for (const double gain : {1.0, 1e6}) {
        S8Case c;
        c.shape = s8_shape(5, 7, 40, 37, 3, 1, 1, i % 2 ? Padding::kZero : Padding::kCircular);
        c.fill = fill;
        c.in_zp = zp;
        c.out_zp = -zp - 1;
        c.gain = gain;
        c.activation = static_cast<Activation>(i % 3);
        failures += check_case(c, 4000 + i, 2);
        ++i;
      }
    }
  }
  for (const int fill : {1, 2}) {
    S8Case c;
    c.shape = s8_shape(1, 2, 65000, 17, 1, 1, 0, Padding::kZero);
    c.fill = fill;
    c.in_zp = fill == 1 ? -128 : 127;  // |x - z| = 255 everywhere
    c.bias = false;
    c.gain = 1e3;
    failures += check_case(c, 4100 + fill, 1);
  }
  EXPECT_EQ(failures, 0);
}

// Bits must not depend on the task grid or the thread count.
TEST(S8Conv2d, IdenticalBitsForEveryThreadCount) {
  S8Case c;
  c.shape = s8_shape(11, 17, 72, 130, 3, 2, 1, Padding::kCircular);
  c.activation = Activation::kPrelu;
  c.in_zp = -3;
  c.out_zp = 4;
  for (int threads = 1; threads <= 4; ++threads) EXPECT_EQ(check_case(c, 5000, threads), 0);
}

// Names the kernels this run covers (qemu's -cpu max, for instance, adds the dot product).
TEST(S8Conv2d, UsableKernelsIncludeThePortableOne) {
  bool scalar = false;
  for (const S8Conv2dUkernel* k : usable_ukernels()) {
    std::printf("usable: %s\n", k->name);
    scalar = scalar || k->isa == Isa::kScalar;
  }
  EXPECT_TRUE(scalar);
}

// A narrow full-resolution layer (4 or 16 output channels, one vector in every tile): the tile
// with more pixels is taken when the costs differ only by a few padded pixels (256 x 512 =
// 131072 pixels: 8-pixel tiles pad none, 14-pixel tiles 6).
TEST(S8Conv2d, NarrowLayersTakeTheTileWithMorePixels) {
  for (int cout : {4, 16}) {
    const Conv2dShape s = s8_shape(256, 512, 4, cout, 3, 1, 1, Padding::kCircular);
    for (Isa isa : usable_isas()) {
      const S8Conv2dUkernel* k = s8_conv2d_choose(s, isa);
      ASSERT_NE(k, nullptr);
      for (const S8Conv2dUkernel& other : s8_conv2d_ukernels()) {
        if (other.isa == k->isa && other.extension == k->extension && other.nr >= cout &&
            s8_conv2d_ukernel_usable(other)) {
          EXPECT_GE(k->mr, other.mr) << k->name << " chosen over " << other.name;
        }
      }
    }
  }
}

TEST(S8Conv2d, ChooseFollowsTheIsaAndNeverFails) {
  const Conv2dShape s = s8_shape(8, 8, 64, 64, 3, 1, 1, Padding::kZero);
  for (Isa isa : usable_isas()) {
    const S8Conv2dUkernel* k = s8_conv2d_choose(s, isa);
    ASSERT_NE(k, nullptr);
    EXPECT_TRUE(s8_conv2d_ukernel_usable(*k)) << k->name;
    if (isa == Isa::kScalar) {
      EXPECT_EQ(k->isa, Isa::kScalar);
    }
    if (isa == Isa::kAvx512 && isa_extension_usable(IsaExtension::kAvx512Vnni)) {
      EXPECT_EQ(k->extension, IsaExtension::kAvx512Vnni);
    }
    if (isa == Isa::kNeon && isa_extension_usable(IsaExtension::kNeonDot)) {
      EXPECT_EQ(k->extension, IsaExtension::kNeonDot);
    }
  }
}

TEST(S8Conv2d, PackRejectsBadParameters) {
  S8Case c;
  c.shape = s8_shape(4, 4, 8, 8, 3, 1, 1, Padding::kZero);
  const S8Conv2dUkernel& k = *s8_conv2d_choose(c.shape, Isa::kScalar);
  AlignedBuffer buf(s8_conv2d_packed_bytes(c.shape, k));
  PackedS8Conv2d out;
  {
    S8Data d(c, 1);
    d.mult[3] = 12345;  // below 2^30
    EXPECT_FALSE(s8_conv2d_pack(d.params(c), k, buf.span(), &out).is_ok());
  }
  {
    S8Data d(c, 1);
    d.shift[0] = 30;
    EXPECT_FALSE(s8_conv2d_pack(d.params(c), k, buf.span(), &out).is_ok());
  }
  {
    S8Data d(c, 1);
    S8Conv2dParams p = d.params(c);
    p.in_zero_point = 128;
    EXPECT_FALSE(s8_conv2d_pack(p, k, buf.span(), &out).is_ok());
    p = d.params(c);
    p.activation = Activation::kPrelu;
    p.requant.neg_multiplier = nullptr;
    EXPECT_FALSE(s8_conv2d_pack(p, k, buf.span(), &out).is_ok());
    p = d.params(c);
    EXPECT_FALSE(s8_conv2d_pack(p, k, buf.span().first(buf.span().size() - 1), &out).is_ok());
    EXPECT_TRUE(s8_conv2d_pack(p, k, buf.span(), &out).is_ok());
    S8Conv2dArgs a = d.args();
    a.in_pixel_stride = 7;
    EXPECT_FALSE(s8_conv2d_check_args(out, a).is_ok());
  }
}

}  // namespace
}  // namespace panonav::kernels
