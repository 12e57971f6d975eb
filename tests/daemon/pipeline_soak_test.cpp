// SPDX-License-Identifier: Apache-2.0
// Soak (PANONAV_LONG_TESTS): 10,000 frames through the whole pipeline with heartbeats and
// statistics, then flat memory: no allocation at all after the first 500 frames, and the
// resident set no larger at the end than after warm-up (beyond page-level noise).
#include <gtest/gtest.h>

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <thread>

#include "common/alloc_counter.hpp"
#include "daemon/pipeline_fixture.hpp"

namespace panonav_test {
namespace {

using panonav::app::Pipeline;

long rss_kib() {
  std::ifstream statm("/proc/self/statm");
  long size = 0, resident = 0;
  statm >> size >> resident;
  return resident * (sysconf(_SC_PAGESIZE) / 1024);
}

void wait_for_scans(const Pipeline& p, std::uint64_t n) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::minutes(30);
  while (p.stats().scans_sent < n && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_GE(p.stats().scans_sent, n);
}

TEST_F(PipelineTest, TenThousandFramesInFlatMemory) {
  constexpr int kFrames = 10000;
  MockCamera mock(MockCamera::rgb24(kSceneW, kSceneH));
  mock.frames(kFrames, 0, kFrameNs);
  mock.end();
  CountingCanBus bus;  // 37 frames a scan: too many to keep
  std::atomic<int> lines{0};
  auto o = options();
  o.status_hz = 50;
  o.stats_period_s = 0.5;
  o.log = [&lines](const char*) { lines.fetch_add(1); };
  auto p = Pipeline::create(mock, *perception_, bus, o);
  ASSERT_TRUE(p.is_ok());
  ASSERT_TRUE((*p)->start().is_ok());
  wait_for_scans(**p, 500);
  // Reading /proc allocates (the stream), so RSS is read outside the counted window.
  const long rss = rss_kib();
  const std::uint64_t allocs = panonav::testing::allocation_count();
  wait_for_scans(**p, kFrames);
  const std::uint64_t allocs_end = panonav::testing::allocation_count();
  const long rss_end = rss_kib();
  while (!(*p)->finished()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_TRUE((*p)->stop().is_ok());
  EXPECT_EQ(allocs_end - allocs, 0u) << "allocations over " << kFrames - 500 << " frames";
  EXPECT_LE(rss_end - rss, 256) << "RSS grew from " << rss << " KiB to " << rss_end << " KiB";
  const panonav::app::PipelineStats st = (*p)->stats();
  EXPECT_EQ(st.frames_inferred, static_cast<std::uint64_t>(kFrames));
  EXPECT_EQ(st.failsafe_scans, 0u);
  EXPECT_GT(lines.load(), 0);
  EXPECT_GE(bus.sent.load(), static_cast<std::uint64_t>(kFrames) * 37);
  std::printf("soak: %d frames, %llu heartbeats, RSS %ld -> %ld KiB, %d stats lines\n", kFrames,
              static_cast<unsigned long long>(st.status_sent), rss, rss_end, lines.load());
}

}  // namespace
}  // namespace panonav_test
