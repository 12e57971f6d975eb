// SPDX-License-Identifier: Apache-2.0
#include "base/thread_pool.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <vector>

namespace panonav {
namespace {

TEST(ThreadPool, RunsEveryTaskExactlyOnce) {
  for (int threads : {1, 2, 3, 5}) {
    ThreadPool pool(threads);
    std::vector<std::atomic<int>> hits(1000);
    std::atomic<int> bad_worker{0};
    for (int rep = 0; rep < 20; ++rep) {
      pool.run(1000, [&](int t, int w) {
        hits[static_cast<std::size_t>(t)].fetch_add(1);
        if (w < 0 || w >= threads) bad_worker.fetch_add(1);
      });
    }
    for (auto& h : hits) EXPECT_EQ(h.load(), 20);
    EXPECT_EQ(bad_worker.load(), 0);
  }
}

TEST(ThreadPool, ZeroTasksReturnsImmediately) {
  ThreadPool pool(2);
  int calls = 0;
  pool.run(0, [&](int, int) { ++calls; });
  EXPECT_EQ(calls, 0);
}

}  // namespace
}  // namespace panonav
