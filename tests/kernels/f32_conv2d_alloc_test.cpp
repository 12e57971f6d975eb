// SPDX-License-Identifier: Apache-2.0
// The per-frame path must not allocate: count every operator new in this test binary while
// the packed convolution runs on a thread pool.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "base/aligned_buffer.hpp"
#include "base/thread_pool.hpp"
#include "conv2d_test_util.hpp"
#include "kernels/dispatch.hpp"
#include "kernels/f32_conv2d.hpp"
#include "kernels/f32_conv2d_packed.hpp"

namespace {
std::atomic<long> g_news{0};
}  // namespace

// Replacements for the whole test binary; they only count and forward to malloc. The C
// allocator is reached through volatile pointers so that GCC cannot pair a free() with the
// new-expression that allocated (its -Wmismatched-new-delete would fire).
namespace {
void* (*volatile g_malloc)(std::size_t) = std::malloc;
void (*volatile g_free)(void*) = std::free;
}  // namespace

void* operator new(std::size_t n) {
  g_news.fetch_add(1, std::memory_order_relaxed);
  if (void* p = g_malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  return operator new(n);
}
void operator delete(void* p) noexcept {
  g_free(p);
}
void operator delete[](void* p) noexcept {
  g_free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  g_free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  g_free(p);
}

namespace panonav::kernels {
namespace {

TEST(F32Conv2dAllocations, RunAllocatesNothing) {
  {  // the counter sees allocations at all (an explicit call cannot be elided)
    const long start = g_news.load();
    ::operator delete(::operator new(16));
    EXPECT_GT(g_news.load(), start);
  }
  testing::ConvCase c;
  c.shape = testing::make_shape(12, 20, 24, 40, 3, 1, 1, Padding::kCircular);
  c.activation = Activation::kPrelu;
  c.residual_mode = ResidualMode::kAfterActivation;
  testing::ConvData d(c, 3);
  ThreadPool pool(2);
  for (Isa isa : usable_isas()) {
    const F32Conv2dUkernel* k = f32_conv2d_choose(c.shape, isa);
    ASSERT_NE(k, nullptr);
    AlignedBuffer packed_buf(f32_conv2d_packed_bytes(c.shape, *k));
    PackedConv2d packed;
    ASSERT_TRUE(f32_conv2d_pack(d.params(c), *k, packed_buf.span(), &packed).is_ok());
    const F32Conv2dTasks tasks = f32_conv2d_tasks(packed, pool.threads());
    const std::size_t sb = f32_conv2d_scratch_bytes(packed);
    AlignedBuffer scratch(sb * pool.threads());
    const Conv2dArgs args = d.args(c);
    auto body = [&](int t, int w) {
      f32_conv2d_run(packed, args, tasks, t, scratch.data() + sb * w);
    };
    pool.run(tasks.count(), body);  // warm-up outside the count
    const long before = g_news.load();
    for (int rep = 0; rep < 3; ++rep) pool.run(tasks.count(), body);
    EXPECT_EQ(g_news.load() - before, 0) << isa_name(isa);
  }
}

}  // namespace
}  // namespace panonav::kernels
