// SPDX-License-Identifier: Apache-2.0
// The int8 per-frame path must not allocate: the packed convolution on a thread pool and the
// add, counted by tests/common/alloc_counter (its own binary: kernels_test replaces operator
// new itself).
#include <gtest/gtest.h>

#include <vector>

#include "base/aligned_buffer.hpp"
#include "base/thread_pool.hpp"
#include "common/alloc_counter.hpp"
#include "kernels/dispatch.hpp"
#include "kernels/s8_add.hpp"
#include "kernels/s8_conv2d_packed.hpp"
#include "s8_test_util.hpp"

namespace panonav::kernels {
namespace {

TEST(S8Conv2dAllocations, RunAndAddAllocateNothing) {
  {  // the counter sees allocations at all
    const std::uint64_t start = panonav::testing::allocation_count();
    ::operator delete(::operator new(16));
    EXPECT_GT(panonav::testing::allocation_count(), start);
  }
  testing::S8Case c;
  c.shape = testing::s8_shape(12, 20, 24, 40, 3, 1, 1, Padding::kCircular);
  c.activation = Activation::kPrelu;
  c.in_zp = -9;
  testing::S8Data d(c, 3);
  ThreadPool pool(2);
  for (const S8Conv2dUkernel& k : s8_conv2d_ukernels()) {
    if (!s8_conv2d_ukernel_usable(k)) continue;
    AlignedBuffer packed_buf(s8_conv2d_packed_bytes(c.shape, k));
    PackedS8Conv2d packed;
    ASSERT_TRUE(s8_conv2d_pack(d.params(c), k, packed_buf.span(), &packed).is_ok());
    const S8Conv2dTasks tasks = s8_conv2d_tasks(packed, pool.threads());
    const std::size_t sb = s8_conv2d_scratch_bytes(packed);
    AlignedBuffer scratch(sb * pool.threads());
    const S8Conv2dArgs args = d.args();
    auto body = [&](int t, int w) {
      s8_conv2d_run(packed, args, tasks, t, scratch.data() + sb * w);
    };
    pool.run(tasks.count(), body);  // warm-up outside the count
    const std::uint64_t before = panonav::testing::allocation_count();
    for (int rep = 0; rep < 3; ++rep) pool.run(tasks.count(), body);
    EXPECT_EQ(panonav::testing::allocation_count(), before) << k.name;
  }
  std::vector<std::int8_t> a(12 * 20 * 24, 3), b(12 * 20 * 24, -7);
  S8AddParams p;
  p.a_multiplier = 1 << 30;
  p.b_multiplier = -(1 << 29);
  const std::uint64_t before = panonav::testing::allocation_count();
  s8_add__scalar({a.data(), 12, 20, 24, 24}, {b.data(), 12, 20, 24, 24}, {a.data(), 12, 20, 24, 24},
                 p, 0, 12);
  EXPECT_EQ(panonav::testing::allocation_count(), before);
}

}  // namespace
}  // namespace panonav::kernels
