// SPDX-License-Identifier: Apache-2.0
// Fault injection, one test per fault the daemon must survive: camera timeout, camera unplug,
// inference error, CAN write failure (brief and lasting) and bus-off. Each checks that the
// daemon keeps running, that the heartbeat carries the fault bit while it lasts, that scans are
// fail-safe (all unknown) meanwhile, and that everything is back to normal once it clears.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "daemon/pipeline_fixture.hpp"
#include "daemon/test_cameras.hpp"

namespace panonav_test {
namespace {

using panonav::app::Pipeline;

// Scans in order as N (a real scan, equal to the directly computed one for its frame), F
// (fail-safe: all unknown) or S (the stop scan); `frames` maps each N to its scene.
std::string pattern(const Decoded& d) {
  std::string s;
  for (const panonav_can_scan& scan : d.scans) {
    s += is_stop(scan) ? 'S' : all_unknown(scan) ? 'F' : 'N';
  }
  return s;
}

// Health bits of the heartbeats, in order, with runs of equal values collapsed.
std::vector<std::uint8_t> health_runs(const Decoded& d) {
  std::vector<std::uint8_t> runs;
  for (const panonav_can_status& s : d.statuses) {
    if (runs.empty() || runs.back() != s.health) runs.push_back(s.health);
  }
  return runs;
}

bool had(const std::vector<std::uint8_t>& runs, std::uint8_t bit) {
  for (std::uint8_t h : runs) {
    if ((h & bit) != 0) return true;
  }
  return false;
}

class PipelineFaultTest : public PipelineTest {
 protected:
  // The real scans must be the frames' own, in order: frames 0, 1, 2 ... of the script.
  void expect_real_scans_match(const Decoded& d, int frames) {
    int frame = 0;
    for (const panonav_can_scan& scan : d.scans) {
      if (is_stop(scan) || all_unknown(scan)) continue;
      ASSERT_LT(frame, frames);
      EXPECT_TRUE(same_sectors(scan, expected(frame % kSceneCount))) << "frame " << frame;
      ++frame;
    }
    EXPECT_EQ(frame, frames);
  }
};

TEST_F(PipelineFaultTest, CameraTimeoutGivesFailSafeScansAndRecovers) {
  MockCamera mock(MockCamera::rgb24(kSceneW, kSceneH));
  for (int i = 0; i < 4; ++i) mock.frame_with(i * kFrameNs, rgb_[static_cast<std::size_t>(i)]);
  mock.timeout(5);  // 5 x 30 ms without a frame
  for (int i = 4; i < 8; ++i) mock.frame_with(i * kFrameNs, rgb_[static_cast<std::size_t>(i)]);
  mock.end();
  PacedCamera cam(mock, std::chrono::milliseconds(10));
  RecordingCanBus bus(100000);
  auto p = Pipeline::create(cam, *perception_, bus, options());
  ASSERT_TRUE(p.is_ok());
  run_to_end(**p);
  const Decoded d = decode(bus.frames());
  EXPECT_EQ(d.rejected, 0);
  EXPECT_EQ(pattern(d), "NNNNFFFFFNNNNS");  // one fail-safe scan per timeout, then normal
  expect_real_scans_match(d, 8);
  const auto runs = health_runs(d);
  EXPECT_TRUE(had(runs, PANONAV_CAN_HEALTH_CAMERA));
  EXPECT_EQ(runs.front(), 0) << "healthy before the fault";
  EXPECT_EQ(runs.back(), 0) << "healthy again after it";
  EXPECT_EQ((*p)->stats().camera_timeouts, 5u);
  EXPECT_EQ((*p)->stats().failsafe_scans, 5u);
}

TEST_F(PipelineFaultTest, CameraUnplugGivesFailSafeScansAndRecoversAfterReopen) {
  MockCamera mock(MockCamera::rgb24(kSceneW, kSceneH));
  for (int i = 0; i < 3; ++i) mock.frame_with(i * kFrameNs, rgb_[static_cast<std::size_t>(i)]);
  mock.unplug(6);  // six failing calls, then the device is back
  for (int i = 3; i < 8; ++i) mock.frame_with(i * kFrameNs, rgb_[static_cast<std::size_t>(i)]);
  mock.end();
  PacedCamera cam(mock, std::chrono::milliseconds(10));
  RecordingCanBus bus(100000);
  auto p = Pipeline::create(cam, *perception_, bus, options());
  ASSERT_TRUE(p.is_ok());
  run_to_end(**p);
  const Decoded d = decode(bus.frames());
  EXPECT_EQ(d.rejected, 0);
  // Fail-safe scans while the camera gives nothing for a camera timeout (30 ms), one per
  // timeout at most, not one per failed call; the errors last at least 6 x 10 ms.
  const std::string got = pattern(d);
  const std::size_t fs = std::count(got.begin(), got.end(), 'F');
  EXPECT_EQ(got, "NNN" + std::string(fs, 'F') + "NNNNNS");
  EXPECT_GE(fs, 1u);
  EXPECT_LE(fs, 3u);
  expect_real_scans_match(d, 8);
  const auto runs = health_runs(d);
  EXPECT_TRUE(had(runs, PANONAV_CAN_HEALTH_CAMERA));
  EXPECT_EQ(runs.back(), 0);
  EXPECT_EQ((*p)->stats().camera_errors, 6u);
  EXPECT_EQ(mock.stats().reopens, 1u);
}

// Inference that takes its time, so that frames wait in the hand-over.
class SlowInference : public panonav::app::SceneInference {
 public:
  explicit SlowInference(panonav::app::SceneInference& inner) : inner_(inner) {}
  panonav::Status run(const float* input, panonav::SectorScan& out) override {
    std::this_thread::sleep_for(std::chrono::milliseconds(80));
    return inner_.run(input, out);
  }
  int input_width() const override { return inner_.input_width(); }
  int input_height() const override { return inner_.input_height(); }
  int sectors() const override { return inner_.sectors(); }

 private:
  panonav::app::SceneInference& inner_;
};

TEST_F(PipelineFaultTest, ABadFrameDoesNotDisplaceTheGoodFrameBeforeIt) {
  // Not in lockstep, as the daemon runs: frame 1 waits in the hand-over while frame 0 is being
  // inferred, and the camera errors right after it must not push it out.
  MockCamera mock(MockCamera::rgb24(kSceneW, kSceneH));
  mock.frame_with(0, rgb_[0]).frame_with(kFrameNs, rgb_[1]);
  mock.fail(panonav::data_loss("mock: corrupt frame (frame skipped)"));
  mock.fail(panonav::io_error("mock: EIO"));
  mock.end();
  // 30 ms between frames: frame 0 is taken before frame 1 comes; inference then takes 80 ms.
  PacedCamera cam(mock, std::chrono::milliseconds(30));
  SlowInference slow(*perception_);
  RecordingCanBus bus(100000);
  auto o = options();
  o.lockstep = false;
  o.camera_timeout = std::chrono::milliseconds(500);
  std::vector<std::string> lines;
  std::mutex lines_mutex;
  o.log = [&](const char* line) {
    std::lock_guard<std::mutex> lock(lines_mutex);
    lines.emplace_back(line);
  };
  auto p = Pipeline::create(cam, slow, bus, o);
  ASSERT_TRUE(p.is_ok());
  run_to_end(**p);
  const Decoded d = decode(bus.frames());
  EXPECT_EQ(pattern(d), "NNS");
  expect_real_scans_match(d, 2);
  EXPECT_EQ((*p)->stats().frames_inferred, 2u);
  EXPECT_EQ((*p)->stats().camera_errors, 2u);
  EXPECT_EQ((*p)->stats().failsafe_scans, 0u);
  // Each error reached the log with its message.
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0], "camera error: mock: corrupt frame (frame skipped)");
  EXPECT_EQ(lines[1], "camera error: mock: EIO");
}

TEST_F(PipelineFaultTest, InferenceErrorGivesFailSafeScansAndRecovers) {
  MockCamera mock(MockCamera::rgb24(kSceneW, kSceneH));
  for (int i = 0; i < 8; ++i) mock.frame_with(i * kFrameNs, rgb_[static_cast<std::size_t>(i)]);
  mock.end();
  PacedCamera cam(mock, std::chrono::milliseconds(25));
  FaultyInference faulty(*perception_, 2, 5);  // frames 2, 3, 4 fail
  RecordingCanBus bus(100000);
  auto p = Pipeline::create(cam, faulty, bus, options());
  ASSERT_TRUE(p.is_ok());
  run_to_end(**p);
  const Decoded d = decode(bus.frames());
  EXPECT_EQ(d.rejected, 0);
  EXPECT_EQ(pattern(d), "NNFFFNNNS");
  const int real[] = {0, 1, 5, 6, 7};
  int k = 0;
  for (const panonav_can_scan& scan : d.scans) {
    if (is_stop(scan) || all_unknown(scan)) continue;
    EXPECT_TRUE(same_sectors(scan, expected(real[k]))) << "frame " << real[k];
    ++k;
  }
  const auto runs = health_runs(d);
  EXPECT_TRUE(had(runs, PANONAV_CAN_HEALTH_INFERENCE));
  EXPECT_FALSE(had(runs, PANONAV_CAN_HEALTH_CAMERA));
  EXPECT_EQ(runs.back(), 0);
  EXPECT_EQ((*p)->stats().inference_errors, 3u);
  EXPECT_EQ((*p)->stats().frames_inferred, 5u);
}

// Runs `frames` frames 10 ms apart and calls `during` once `after` scans have gone out.
template <typename F>
Decoded run_with(PipelineTest& t, Pipeline& p, RecordingCanBus& bus, int after, F during) {
  EXPECT_TRUE(p.start().is_ok());
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (p.stats().scans_sent < static_cast<std::uint64_t>(after) &&
         std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  during();
  while (!p.finished() && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  EXPECT_TRUE(p.finished());
  EXPECT_TRUE(p.stop().is_ok());
  (void)t;
  return decode(bus.frames());
}

MockCamera scenes(const std::vector<std::vector<std::uint8_t>>& rgb, int frames) {
  MockCamera mock(MockCamera::rgb24(kSceneW, kSceneH));
  for (int i = 0; i < frames; ++i) {
    mock.frame_with(i * kFrameNs, rgb[static_cast<std::size_t>(i % kSceneCount)]);
  }
  mock.end();
  return mock;
}

TEST_F(PipelineFaultTest, FailingWritesRaiseTheBusFaultAndItClearsAfterRecovery) {
  MockCamera mock = scenes(rgb_, 40);
  PacedCamera cam(mock, std::chrono::milliseconds(10));
  RecordingCanBus bus(100000);
  auto p = Pipeline::create(cam, *perception_, bus, options());  // tx_timeout 0
  ASSERT_TRUE(p.is_ok());
  bool faulted_while_failing = false;
  const Decoded d = run_with(*this, **p, bus, 10, [&] {
    bus.fail_sends = true;
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(150);
    while (std::chrono::steady_clock::now() < until) {
      faulted_while_failing |= ((*p)->faults() & PANONAV_CAN_HEALTH_BUS) != 0;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    bus.fail_sends = false;
  });
  EXPECT_TRUE(faulted_while_failing);
  EXPECT_GT((*p)->stats().can_errors, 0u);
  // What got through: real scans, then (once writes work again) at most one fail-safe scan,
  // sent before the first good write cleared the fault (a heartbeat may clear it first), then
  // real scans again and the stop scan.
  const std::string pat = pattern(d);
  ASSERT_GE(pat.size(), 4u);
  EXPECT_EQ(pat.back(), 'S');
  const std::size_t f = pat.find('F');
  if (f != std::string::npos) {
    EXPECT_EQ(pat.find('F', f + 1), std::string::npos) << pat;
  }
  const std::size_t last_real = pat.rfind('N');
  ASSERT_NE(last_real, std::string::npos);
  EXPECT_TRUE(f == std::string::npos || last_real > f) << "real scans after recovery: " << pat;
  // Heartbeats that got out while the fault was set say so; the last ones are clean.
  EXPECT_EQ(health_runs(d).back(), 0);
  EXPECT_EQ((*p)->faults(), 0);
}

TEST_F(PipelineFaultTest, WriteFailuresShorterThanTheTxTimeoutAreNoFault) {
  MockCamera mock = scenes(rgb_, 30);
  PacedCamera cam(mock, std::chrono::milliseconds(10));
  RecordingCanBus bus(100000);
  auto o = options();
  o.tx_timeout = std::chrono::milliseconds(10000);
  auto p = Pipeline::create(cam, *perception_, bus, o);
  ASSERT_TRUE(p.is_ok());
  bool faulted = false;
  const Decoded d = run_with(*this, **p, bus, 5, [&] {
    bus.fail_sends = true;
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(60);
    while (std::chrono::steady_clock::now() < until) {
      faulted |= ((*p)->faults() & PANONAV_CAN_HEALTH_BUS) != 0;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    bus.fail_sends = false;
  });
  EXPECT_FALSE(faulted);
  EXPECT_GT((*p)->stats().can_errors, 0u);
  EXPECT_EQ(pattern(d).find('F'), std::string::npos) << pattern(d);
}

TEST_F(PipelineFaultTest, BusOffIsReportedInTheHeartbeatAndClears) {
  MockCamera mock = scenes(rgb_, 40);
  PacedCamera cam(mock, std::chrono::milliseconds(10));
  RecordingCanBus bus(100000);
  auto p = Pipeline::create(cam, *perception_, bus, options());
  ASSERT_TRUE(p.is_ok());
  const Decoded d = run_with(*this, **p, bus, 10, [&] {
    bus.bus_off = true;  // frames still "go out", but the controller says bus-off
    std::this_thread::sleep_for(std::chrono::milliseconds(120));
    bus.bus_off = false;
  });
  EXPECT_EQ(d.rejected, 0);
  const auto runs = health_runs(d);
  EXPECT_TRUE(had(runs, PANONAV_CAN_HEALTH_BUS));
  EXPECT_EQ(runs.front(), 0);
  EXPECT_EQ(runs.back(), 0);
  // Real scans, fail-safe ones while bus-off, real ones again.
  const std::string pat = pattern(d);
  const std::size_t f = pat.find('F');
  ASSERT_NE(f, std::string::npos) << pat;
  const std::size_t after = pat.find_first_not_of('F', f);
  EXPECT_EQ(pat.find('F', after), std::string::npos) << pat;
  EXPECT_EQ(pat[after], 'N') << pat;
  EXPECT_EQ(pat.back(), 'S');
}

}  // namespace
}  // namespace panonav_test
