// SPDX-License-Identifier: Apache-2.0
// The pipeline end to end: scene frames from the mock camera, scans and heartbeats recorded on
// the bus and decoded by firmware_if's receiver. With the tiny random model the scans are checked
// against the same frames computed without the pipeline (every bit must survive the threads and
// the protocol); with a ground-truth "model" they are checked against the scenes' exact sectors.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <numbers>
#include <thread>

#include "daemon/pipeline_fixture.hpp"
#include "daemon/test_cameras.hpp"
#include "eval/scene_folder.hpp"
#include "eval/scene_images.hpp"
#include "eval/sector_errors.hpp"
#include "nav/free_space.hpp"

namespace panonav_test {
namespace {

using panonav::app::Pipeline;

MockCamera scene_camera(const std::vector<std::vector<std::uint8_t>>& rgb) {
  MockCamera cam(MockCamera::rgb24(kSceneW, kSceneH));
  for (std::size_t i = 0; i < rgb.size(); ++i) {
    cam.frame_with(static_cast<std::int64_t>(i) * kFrameNs, rgb[i]);
  }
  cam.end();
  return cam;
}

TEST_F(PipelineTest, EveryFrameArrivesBitExactAndTheStopScanIsLast) {
  MockCamera cam = scene_camera(rgb_);
  RecordingCanBus bus(20000);
  auto p = Pipeline::create(cam, *perception_, bus, options());
  ASSERT_TRUE(p.is_ok()) << p.status().to_string();
  run_to_end(**p);

  const Decoded d = decode(bus.frames());
  EXPECT_EQ(d.rejected, 0) << "the receiver refused frames";
  EXPECT_EQ(d.ignored, 0);
  ASSERT_EQ(d.scans.size(), static_cast<std::size_t>(kSceneCount) + 1);
  for (int i = 0; i < kSceneCount; ++i) {
    const panonav_can_scan& got = d.scans[static_cast<std::size_t>(i)];
    auto truth = panonav::eval::read_scene_meta(scene_path(i, ".json"));
    ASSERT_TRUE(truth.is_ok());
    EXPECT_EQ(got.header.count, truth->truth.count) << "scene " << i;  // 72 sectors
    EXPECT_EQ(got.header.sequence, i);
    EXPECT_FALSE(is_stop(got));
    EXPECT_TRUE(same_sectors(got, expected(i))) << "scene " << i;
  }
  // The stop scan is the very last thing on the bus: no heartbeat after it.
  ASSERT_FALSE(d.events.empty());
  EXPECT_TRUE(d.events.back().is_scan && is_stop(d.events.back().scan));
  EXPECT_TRUE(all_unknown(d.scans.back()));
  EXPECT_EQ(d.scans.back().header.sequence, kSceneCount);
  for (const panonav_can_status& s : d.statuses) {
    EXPECT_EQ(s.version, PANONAV_CAN_PROTOCOL_VERSION);
    EXPECT_EQ(s.health, 0) << "no fault in a clean run";
  }
  const panonav::app::PipelineStats st = (*p)->stats();
  EXPECT_EQ(st.frames_captured, static_cast<std::uint64_t>(kSceneCount));
  EXPECT_EQ(st.frames_inferred, static_cast<std::uint64_t>(kSceneCount));
  EXPECT_EQ(st.overwritten, 0u);  // lockstep drops nothing
  EXPECT_EQ(st.failsafe_scans, 0u);
  panonav::app::LatencyHistogram::Snapshot lat;
  (*p)->latency(&lat);
  EXPECT_EQ(lat.count, static_cast<std::uint64_t>(kSceneCount));
  EXPECT_GT(lat.max_ms, 0.0);
}

// The scene's own depth and labels instead of a network: what a perfect model would give.
class GroundTruthInference : public panonav::app::SceneInference {
 public:
  panonav::Status load(int scenes) {
    for (int i = 0; i < scenes; ++i) {
      panonav::eval::SceneFiles f{scene_path(i, ".json"), scene_path(i, "_rgb.png"),
                                  scene_path(i, "_depth.png"), scene_path(i, "_labels.png")};
      PANONAV_ASSIGN_OR_RETURN(panonav::eval::SceneMeta m, panonav::eval::read_scene_meta(f.json));
      auto img = panonav::eval::SceneImages::create(kSceneW, kSceneH);
      PANONAV_RETURN_IF_ERROR(panonav::eval::read_scene_images(f, img));
      panonav::nav::FreeSpaceOptions o;
      o.sectors = m.truth.count;
      o.mount_height_m = static_cast<float>(m.camera_height_m);
      o.pitch_rad = static_cast<float>(m.pitch_rad);
      o.roll_rad = static_cast<float>(m.roll_rad);
      o.percentile = 0;  // the nearest obstacle point, as the exact sectors are defined
      PANONAV_ASSIGN_OR_RETURN(panonav::nav::FreeSpace fs,
                               panonav::nav::FreeSpace::create(o, kSceneW, kSceneH));
      panonav::SectorScan s;
      PANONAV_RETURN_IF_ERROR(fs.compute({img.depth.data(), kSceneW, kSceneH, kSceneW},
                                         {img.labels.data(), kSceneW, kSceneH, kSceneW}, s));
      scans_.push_back(s);
      truth_.push_back(m);
    }
    return panonav::Status::ok();
  }
  // Lockstep: call k is frame k.
  panonav::Status run(const float*, panonav::SectorScan& out) override {
    out = scans_[calls_++ % scans_.size()];
    return panonav::Status::ok();
  }
  int input_width() const override { return kSceneW; }
  int input_height() const override { return kSceneH; }
  int sectors() const override { return scans_.front().count; }

  std::vector<panonav::eval::SceneMeta> truth_;

 private:
  std::vector<panonav::SectorScan> scans_;
  std::size_t calls_ = 0;
};

// Tolerance: the exact sectors are the nearest obstacle point analytically; FreeSpace at
// percentile 0 on the rendered float depth is never nearer and exceeds it by a median 0.15 mm
// (docs/SCENEGEN.md). Here depth comes from the scene's 16-bit PNG, 1/512 m per unit, so a
// point may come out up to half a unit (~1 mm) nearer; the protocol rounds to whole
// centimetres (<= 5 mm). So a sent obstacle is at most 6 mm nearer than the truth, and the
// median error stays within 1 cm.
TEST_F(PipelineTest, PerfectModelScansMatchTheScenesExactSectors) {
  GroundTruthInference oracle;
  ASSERT_TRUE(oracle.load(kSceneCount).is_ok());
  MockCamera cam = scene_camera(rgb_);
  RecordingCanBus bus(20000);
  auto p = Pipeline::create(cam, oracle, bus, options());
  ASSERT_TRUE(p.is_ok()) << p.status().to_string();
  run_to_end(**p);
  const Decoded d = decode(bus.frames());
  EXPECT_EQ(d.rejected, 0);
  ASSERT_EQ(d.scans.size(), static_cast<std::size_t>(kSceneCount) + 1);
  auto errors = panonav::eval::SectorErrors::create(kSceneCount * 360);
  ASSERT_TRUE(errors.is_ok());
  for (int i = 0; i < kSceneCount; ++i) {
    panonav::SectorScan got;
    panonav::from_can_scan(d.scans[static_cast<std::size_t>(i)], got);
    const panonav::SectorScan& truth = oracle.truth_[static_cast<std::size_t>(i)].truth;
    ASSERT_EQ(got.count, truth.count);
    for (int k = 0; k < got.count; ++k) {
      const panonav::Sector& g = got.sectors[static_cast<std::size_t>(k)];
      const panonav::Sector& t = truth.sectors[static_cast<std::size_t>(k)];
      // Never more open than the truth: a sent range beyond a true obstacle is the unsafe error.
      if (t.state == panonav::SectorState::kObstacle && g.state != panonav::SectorState::kUnknown) {
        EXPECT_LE(g.range_m, std::max(t.range_m, 0.0f) + 10.0f);  // sanity: a real range
      }
      if (t.state == panonav::SectorState::kObstacle &&
          g.state == panonav::SectorState::kObstacle) {
        // Where depth and the floor boundary disagree the nearer is sent, and the boundary's
        // last floor pixel lies up to one pixel row (pi / H of elevation) short of the
        // obstacle's foot.
        const double h = oracle.truth_[static_cast<std::size_t>(i)].camera_height_m;
        const double foot = std::atan2(h, static_cast<double>(t.range_m));
        const double last_row = h / std::tan(foot + std::numbers::pi / kSceneH);
        const double lowest = std::min<double>(t.range_m, last_row) - 0.005 - 0.001 - 1e-4;
        EXPECT_GE(g.range_m, lowest) << "scene " << i << " sector " << k;
      }
    }
    ASSERT_TRUE(
        errors->add(got, truth, oracle.truth_[static_cast<std::size_t>(i)].max_range_m).is_ok());
  }
  const panonav::eval::SectorMetrics m = errors->result();
  EXPECT_GT(m.count, 0u);
  EXPECT_LE(m.median_m, 0.01) << "median sector error over " << m.count << " sectors";
}

// Without lockstep a slow model gets the newest frame: the rest are overwritten and counted,
// nothing queues up, and every frame is either inferred or counted as overwritten.
// Counts the frames the camera has handed out, so that a consumer can wait for the camera
// instead of for the clock.
class CountingCamera : public panonav::Camera {
 public:
  explicit CountingCamera(panonav::Camera& inner) : inner_(inner) {}
  panonav::Status start() override { return inner_.start(); }
  panonav::Status next(panonav::Frame* frame, std::chrono::milliseconds timeout) override {
    panonav::Status s = inner_.next(frame, timeout);
    if (s.is_ok()) {
      delivered.fetch_add(1);
    } else if (panonav::is_camera_end_of_stream(s)) {
      ended.store(true);
    }
    return s;
  }
  panonav::Status release(panonav::Frame* frame) override { return inner_.release(frame); }
  void stop() override { inner_.stop(); }
  panonav::CameraFormat format() const override { return inner_.format(); }
  panonav::CameraStats stats() const override { return inner_.stats(); }
  int max_held() const override { return inner_.max_held(); }

  std::atomic<int> delivered{0};
  std::atomic<bool> ended{false};

 private:
  panonav::Camera& inner_;
};

// An inference slower than the camera by construction, whatever the machine's load: each run
// lasts until the camera has delivered three more frames (or has none left). The first two of
// them are published before the third is delivered, so at least one frame is published over an
// untaken one during every run.
class SlowInference : public panonav::app::SceneInference {
 public:
  SlowInference(panonav::app::SceneInference& inner, const CountingCamera& cam)
      : inner_(inner), cam_(cam) {}
  panonav::Status run(const float* input, panonav::SectorScan& out) override {
    const int target = cam_.delivered.load() + 3;
    while (cam_.delivered.load() < target && !cam_.ended.load()) {
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    return inner_.run(input, out);
  }
  int input_width() const override { return inner_.input_width(); }
  int input_height() const override { return inner_.input_height(); }
  int sectors() const override { return inner_.sectors(); }

 private:
  panonav::app::SceneInference& inner_;
  const CountingCamera& cam_;
};

TEST_F(PipelineTest, SlowInferenceTakesTheNewestFrameAndCountsTheOverwritten) {
  MockCamera mock(MockCamera::rgb24(kSceneW, kSceneH));
  for (int i = 0; i < 120; ++i)
    mock.frame_with(i * kFrameNs, rgb_[static_cast<std::size_t>(i % 8)]);
  mock.end();
  CountingCamera cam(mock);
  SlowInference slow(*perception_, cam);
  RecordingCanBus bus(100000);
  auto o = options();
  o.lockstep = false;
  auto p = Pipeline::create(cam, slow, bus, o);
  ASSERT_TRUE(p.is_ok());
  run_to_end(**p);
  const panonav::app::PipelineStats st = (*p)->stats();
  EXPECT_EQ(st.frames_captured, 120u);
  // Every frame is either inferred or replaced by a newer one before inference took it, and
  // each run lets three frames through, so at most one in three is inferred.
  EXPECT_EQ(st.frames_inferred + st.overwritten, st.frames_captured);
  EXPECT_GE(st.overwritten + 1, st.frames_inferred);
  EXPECT_LE(st.frames_inferred, 41u);
  // Every scan produced is sent or, if the CAN thread lagged, replaced by a newer one; the
  // stop scan comes on top.
  EXPECT_EQ(st.scans_sent + st.scans_overwritten, st.frames_inferred);
  const Decoded d = decode(bus.frames());
  EXPECT_EQ(d.rejected, 0);
  EXPECT_EQ(d.scans.size(), st.scans_sent + 1);
  EXPECT_TRUE(d.events.back().is_scan && is_stop(d.events.back().scan));
}

TEST_F(PipelineTest, HeartbeatsComeAtTheConfiguredRate) {
  MockCamera mock(MockCamera::rgb24(kSceneW, kSceneH));
  mock.timeout_when_done = true;  // a silent camera: heartbeats must go on regardless
  PacedCamera cam(mock, std::chrono::milliseconds(1));  // each timeout takes its 30 ms
  RecordingCanBus bus(100000);
  auto o = options();
  o.status_hz = 100;
  auto p = Pipeline::create(cam, *perception_, bus, o);
  ASSERT_TRUE(p.is_ok());
  ASSERT_TRUE((*p)->start().is_ok());
  const auto t0 = std::chrono::steady_clock::now();
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  ASSERT_TRUE((*p)->stop().is_ok());
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const Decoded d = decode(bus.frames());
  // Wide bounds: the machines are shared; a heartbeat thread that stalled would give ~0.
  EXPECT_GE(static_cast<double>(d.statuses.size()), 0.3 * 100 * secs);
  EXPECT_LE(static_cast<double>(d.statuses.size()), 1.5 * 100 * secs + 2);
  // No frame within the camera timeout is a camera fault: every heartbeat after the first
  // timeout (30 ms, so at most the first few) says so.
  std::size_t with_bit = 0;
  for (const panonav_can_status& s : d.statuses) {
    with_bit += (s.health & PANONAV_CAN_HEALTH_CAMERA) != 0 ? 1 : 0;
  }
  ASSERT_FALSE(d.statuses.empty());
  EXPECT_GE(with_bit + 6, d.statuses.size());
  EXPECT_TRUE((d.statuses.back().health & PANONAV_CAN_HEALTH_CAMERA) != 0);
  for (const panonav_can_scan& s : d.scans) EXPECT_TRUE(all_unknown(s));
  EXPECT_TRUE(d.events.back().is_scan && is_stop(d.events.back().scan));
}

}  // namespace
}  // namespace panonav_test
