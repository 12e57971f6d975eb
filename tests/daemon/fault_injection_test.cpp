// SPDX-License-Identifier: Apache-2.0
// Fault injection at random: a camera that fails in every way its real APIs do (a corrupt or
// short frame, EIO, ENODEV, EAGAIN, a timeout, a driver that stalls) and a bus whose sends fail
// (EAGAIN, ENOBUFS, EIO), both on random calls, over a long replay. Whatever the faults, the
// stream reaches its end, no good frame is lost (the run is in lockstep, so each one is
// inferred), every fault is counted where it belongs, memory stays flat and the STOP scan is
// the last thing on the bus. 2,000 frames by default; 100,000 with PANONAV_LONG_TESTS.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <random>
#include <string>

#include "daemon/pipeline_fixture.hpp"
#include "scan_assembler.h"

namespace panonav_test {
namespace {

using panonav::app::Pipeline;

#ifdef PANONAV_LONG_TESTS
constexpr int kFrames = 100000;
#else
constexpr int kFrames = 2000;
#endif

panonav::Status errno_error(int err) {
  return panonav::io_error(std::string("injected: ") + std::strerror(err));
}

long rss_kib() {
  std::ifstream statm("/proc/self/statm");
  long size = 0, resident = 0;
  statm >> size >> resident;
  return resident * (sysconf(_SC_PAGESIZE) / 1024);
}

// A bus that feeds what it is sent straight into the controller's receiver (firmware_if) and
// keeps only counts, so that runs of any length fit; sends fail at random with what a
// SocketCAN write can return. Only the pipeline's CAN thread calls send().
class FaultyDecodingBus : public panonav::CanBus {
 public:
  FaultyDecodingBus(double failure_rate, std::uint32_t seed) : rate_(failure_rate), rng_(seed) {
    panonav_can_rx_init(&rx_, PANONAV_CAN_DEFAULT_BASE_ID, 1000);
  }

  panonav::Status send(const panonav::CanFrame& frame) override {
    ++calls;
    if (faults_on.load(std::memory_order_relaxed) && unit_(rng_) < rate_) {
      ++failed;
      static constexpr int kErrors[] = {EAGAIN, ENOBUFS, EIO};
      return errno_error(kErrors[rng_() % 3]);
    }
    const panonav_can_frame cf = panonav::from_can_frame(frame);
    panonav_can_status st{};
    const int rc = panonav_can_rx_feed(&rx_, &cf, 0, &st);
    if (rc == PANONAV_CAN_RX_SCAN) {
      ++scans;
      last_was_stop = (rx_.scan.header.flags & PANONAV_CAN_SCAN_FLAG_STOP) != 0;
      if (last_was_stop) ++stops;
    } else if (rc == PANONAV_CAN_RX_STATUS) {
      ++statuses;
      // A heartbeat after the stop scan would mean the stop was not the last word.
      if (stops > 0) ++after_stop;
    }
    return panonav::Status::ok();
  }
  panonav::Result<panonav::CanFrame> receive(std::chrono::milliseconds) override {
    return panonav::deadline_exceeded("test bus: nothing");
  }

  std::atomic<bool> faults_on{true};
  std::uint64_t calls = 0, failed = 0, scans = 0, statuses = 0, stops = 0, after_stop = 0;
  bool last_was_stop = false;

 private:
  double rate_;
  std::mt19937 rng_;
  std::uniform_real_distribution<double> unit_{0.0, 1.0};
  panonav_can_rx rx_;
};

struct Script {
  std::uint64_t good = 0, short_frames = 0, errors = 0, timeouts = 0;
};

// `frames` good frames with a fault before about one in eight of them.
Script write_script(MockCamera& mock, const std::vector<std::vector<std::uint8_t>>& rgb, int frames,
                    std::uint32_t seed) {
  std::mt19937 rng(seed);
  Script s;
  std::int64_t t = 0;
  std::vector<int> stored;
  for (const auto& px : rgb) stored.push_back(mock.add_pixels(px));
  for (int i = 0; i < frames; ++i) {
    if (rng() % 8 == 0) {
      switch (rng() % 7) {
        case 0:
          mock.fail(panonav::data_loss("injected: corrupt frame (frame skipped)"));
          ++s.errors;
          break;
        case 1:
          mock.fail(errno_error(EIO));
          ++s.errors;
          break;
        case 2:
          mock.fail(errno_error(ENODEV));
          ++s.errors;
          break;
        case 3:
          mock.fail(errno_error(EAGAIN));
          ++s.errors;
          break;
        case 4:
          mock.timeout();
          ++s.timeouts;
          break;
        case 5:
          mock.stall(2);
          ++s.timeouts;
          break;
        default: {
          // A short read: fewer bytes than the format's frame; the preprocessor refuses it.
          const std::size_t k = rng() % rgb.size();
          mock.frame_of(t, stored[k], rgb[k].size() / 2);
          ++s.short_frames;
          t += kFrameNs;
          break;
        }
      }
    }
    mock.frame_of(t, stored[static_cast<std::size_t>(i) % rgb.size()]);
    ++s.good;
    t += kFrameNs;
  }
  mock.end();
  return s;
}

TEST_F(PipelineTest, RandomCameraAndBusFaultsNeitherStallNorLoseFrames) {
  MockCamera mock(MockCamera::rgb24(kSceneW, kSceneH));
  const Script script = write_script(mock, rgb_, kFrames, 2026);
  FaultyDecodingBus bus(0.002, 7);
  auto o = options();
  o.status_hz = 20;
  o.tx_timeout = std::chrono::milliseconds(20);
  std::atomic<int> log_lines{0};
  o.log = [&log_lines](const char*) { log_lines.fetch_add(1, std::memory_order_relaxed); };
  auto p = Pipeline::create(mock, *perception_, bus, o);
  ASSERT_TRUE(p.is_ok()) << p.status().to_string();
  ASSERT_TRUE((*p)->start().is_ok());

  const auto until = std::chrono::steady_clock::now() + std::chrono::minutes(kFrames / 2000 + 2);
  long rss_warm = 0;
  while (!(*p)->finished() && std::chrono::steady_clock::now() < until) {
    if (rss_warm == 0 &&
        (*p)->stats().frames_inferred >= static_cast<std::uint64_t>(kFrames / 10)) {
      rss_warm = rss_kib();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_TRUE((*p)->finished()) << "the stream did not reach its end: "
                                << (*p)->stats().frames_inferred << " of " << script.good;
  const long rss_end = rss_kib();
  bus.faults_on.store(false);  // the faults were in the stream; the stop must still go out
  EXPECT_TRUE((*p)->stop().is_ok());

  const panonav::app::PipelineStats st = (*p)->stats();
  EXPECT_EQ(st.frames_inferred, script.good) << "good frames lost";
  EXPECT_EQ(st.bad_frames, script.short_frames);
  EXPECT_EQ(st.camera_errors, script.errors);
  EXPECT_EQ(st.camera_timeouts, script.timeouts);
  EXPECT_EQ(st.inference_errors, 0u);
  EXPECT_GT(bus.failed, 0u) << "the bus faults were exercised";
  // A scan's frames go out together; a scan with a failed frame is one failed send.
  EXPECT_GT(st.can_errors, 0u);
  EXPECT_LE(st.can_errors, bus.failed);
  EXPECT_TRUE(bus.last_was_stop) << "the STOP scan is not the last scan";
  EXPECT_EQ(bus.stops, 1u);
  EXPECT_EQ(bus.after_stop, 0u) << "heartbeats after the STOP scan";
  // Every fault reached the log (rate-limited repeats aside), not just a counter.
  EXPECT_GT(log_lines.load(), 0);
  ASSERT_GT(rss_warm, 0);
  EXPECT_LE(rss_end - rss_warm, 2048) << "RSS grew from " << rss_warm << " to " << rss_end;
  std::printf(
      "faults: %d good frames, %llu short, %llu camera errors, %llu timeouts, %llu of %llu "
      "bus sends failed, %llu scans (%llu fail-safe), RSS %ld -> %ld KiB\n",
      kFrames, static_cast<unsigned long long>(script.short_frames),
      static_cast<unsigned long long>(script.errors),
      static_cast<unsigned long long>(script.timeouts), static_cast<unsigned long long>(bus.failed),
      static_cast<unsigned long long>(bus.calls), static_cast<unsigned long long>(st.scans_sent),
      static_cast<unsigned long long>(st.failsafe_scans), rss_warm, rss_end);
}

TEST_F(PipelineTest, TheStopScanIsRetriedWhileTheBusRefusesIt) {
  MockCamera mock(MockCamera::rgb24(kSceneW, kSceneH));
  mock.frame_with(0, rgb_[0]).end();
  FaultyDecodingBus bus(1.0, 3);  // every send fails while faults are on
  bus.faults_on.store(false);
  auto p = Pipeline::create(mock, *perception_, bus, options());
  ASSERT_TRUE(p.is_ok());
  ASSERT_TRUE((*p)->start().is_ok());
  while (!(*p)->finished()) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  bus.faults_on.store(true);
  std::thread heal([&bus] {
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
    bus.faults_on.store(false);
  });
  const panonav::Status s = (*p)->stop();
  heal.join();
  EXPECT_TRUE(s.is_ok()) << s.to_string();
  EXPECT_GT(bus.failed, 0u);
  EXPECT_TRUE(bus.last_was_stop);
}

}  // namespace
}  // namespace panonav_test
