// SPDX-License-Identifier: Apache-2.0
// Zero heap allocations per frame in steady state, counted over every thread of the process
// (tests/common/alloc_counter): capture, preprocessing, inference with its workers, sectors,
// CAN encoding, heartbeats and the periodic statistics line.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "common/alloc_counter.hpp"
#include "daemon/pipeline_fixture.hpp"

namespace panonav_test {
namespace {

using panonav::app::Pipeline;

void wait_for_scans(const Pipeline& p, std::uint64_t n) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (p.stats().scans_sent < n && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_GE(p.stats().scans_sent, n);
}

TEST_F(PipelineTest, SteadyStateAllocatesNothing) {
  MockCamera mock(MockCamera::rgb24(kSceneW, kSceneH));
  mock.frames(400, 0, kFrameNs);  // plain fill frames: the script stores no pixels
  mock.end();
  RecordingCanBus bus(400 * 40 + 10000);
  std::atomic<int> lines{0};
  auto o = options();
  o.status_hz = 100;
  o.stats_period_s = 0.05;
  o.log = [&lines](const char*) { lines.fetch_add(1); };
  auto p = Pipeline::create(mock, *perception_, bus, o);
  ASSERT_TRUE(p.is_ok());
  ASSERT_TRUE((*p)->start().is_ok());
  wait_for_scans(**p, 50);
  const std::uint64_t before = panonav::testing::allocation_count();
  const int lines_before = lines.load();
  wait_for_scans(**p, 350);
  const std::uint64_t after = panonav::testing::allocation_count();
  const int logged = lines.load() - lines_before;
  ASSERT_TRUE((*p)->stop().is_ok());
  EXPECT_EQ(after - before, 0u) << "over 300 frames (malloc counted too: "
                                << panonav::testing::counts_malloc() << ")";
  EXPECT_GT(logged, 0) << "the window should include statistics lines";
  const Decoded d = decode(bus.frames());
  EXPECT_EQ(d.rejected, 0);
  EXPECT_GT(d.statuses.size(), 0u);
}

}  // namespace
}  // namespace panonav_test
