// SPDX-License-Identifier: Apache-2.0
// The daemon's view of FreeSpace's diagnostics: the stats line's depth scale, and a suspect
// mount logged once per episode with the degraded-model health bit on the heartbeat.
#include <gtest/gtest.h>

#include <cmath>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "app/pipeline.hpp"
#include "camera/mock_camera.hpp"
#include "daemon/test_bus.hpp"

namespace panonav_test {
namespace {

using panonav::app::PerceptionReport;
using panonav::app::Pipeline;
using panonav::app::PipelineStats;

constexpr int kW = 64, kH = 32;
constexpr int kFrames = 12;

// Reports a depth scale of 0.77 and, from frame `suspect_from` to `suspect_to` (exclusive), a
// mount 4 degrees rolled against a level configuration; run() gives an all-free scan.
class ScriptedInference : public panonav::app::SceneInference {
 public:
  ScriptedInference(int suspect_from, int suspect_to) : from_(suspect_from), to_(suspect_to) {}
  panonav::Status run(const float*, panonav::SectorScan& out) override {
    out.count = 8;
    out.angle_increment_rad = 2.0f * 3.14159265f / 8.0f;
    for (int i = 0; i < 8; ++i) {
      out.sectors[static_cast<std::size_t>(i)] = {2.0f, panonav::SectorState::kFree};
    }
    ++calls_;
    return panonav::Status::ok();
  }
  int input_width() const override { return kW; }
  int input_height() const override { return kH; }
  int sectors() const override { return 8; }
  PerceptionReport report() const override {
    PerceptionReport r;
    r.depth_scale = 0.77f;
    const int frame = calls_ - 1;
    r.mount_suspect = frame >= from_ && frame < to_;
    r.mount_roll_rad = 4.0f * 3.14159265f / 180.0f;
    r.mount_pitch_rad = -0.5f * 3.14159265f / 180.0f;
    return r;
  }

 private:
  int from_, to_;
  int calls_ = 0;
};

struct Log {
  std::mutex mutex;
  std::vector<std::string> lines;
  int count(const std::string& needle) {
    std::lock_guard<std::mutex> lock(mutex);
    int n = 0;
    for (const std::string& l : lines) n += l.find(needle) != std::string::npos ? 1 : 0;
    return n;
  }
};

struct Outcome {
  std::vector<panonav_can_status> statuses;
  PipelineStats stats;
};

Outcome run(ScriptedInference& model, Log& log) {
  MockCamera cam(MockCamera::rgb24(kW, kH));
  const std::vector<std::uint8_t> rgb(static_cast<std::size_t>(kW) * kH * 3, 100);
  for (int i = 0; i < kFrames; ++i) cam.frame_with(static_cast<std::int64_t>(i) * 33'000'000, rgb);
  cam.end();
  RecordingCanBus bus(20000);
  panonav::app::PipelineOptions o;
  o.lockstep = true;
  o.status_hz = 200;
  o.stats_period_s = 0;
  o.camera_timeout = std::chrono::milliseconds(30);
  o.tx_timeout = std::chrono::milliseconds(0);
  o.log = [&log](const char* line) {
    std::lock_guard<std::mutex> lock(log.mutex);
    log.lines.emplace_back(line);
  };
  auto p = Pipeline::create(cam, model, bus, o);
  EXPECT_TRUE(p.is_ok()) << p.status().to_string();
  Outcome r;
  if (!p.is_ok()) return r;
  EXPECT_TRUE((*p)->start().is_ok());
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (!(*p)->finished() && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  EXPECT_TRUE((*p)->finished());
  r.stats = (*p)->stats();
  EXPECT_TRUE((*p)->stop().is_ok());
  r.statuses = decode(bus.frames()).statuses;
  return r;
}

TEST(PerceptionReport, SuspectMountIsLoggedOnceAndRaisesTheDegradedBit) {
  ScriptedInference model(/*suspect_from=*/3, /*suspect_to=*/kFrames);
  Log log;
  const Outcome r = run(model, log);
  EXPECT_EQ(log.count("mount check: camera looks 4.0 deg rolled / -0.5 deg pitched, "
                      "configured 0.0 / 0.0 deg"),
            1);
  EXPECT_NE(r.stats.faults & PANONAV_CAN_HEALTH_DEGRADED_MODEL, 0);
  // Degraded, not failed: the scans still go out as computed, none fail-safe.
  EXPECT_EQ(r.stats.failsafe_scans, 0u);
  EXPECT_FLOAT_EQ(r.stats.depth_scale, 0.77f);
}

TEST(PerceptionReport, TheDegradedBitClearsWhenTheMountAgreesAgain) {
  ScriptedInference model(/*suspect_from=*/3, /*suspect_to=*/8);
  Log log;
  const Outcome r = run(model, log);
  EXPECT_EQ(log.count("mount check: camera looks"), 1);
  EXPECT_EQ(r.stats.faults & PANONAV_CAN_HEALTH_DEGRADED_MODEL, 0);
}

TEST(PerceptionReport, AGoodMountLogsNothing) {
  ScriptedInference model(kFrames, kFrames);
  Log log;
  const Outcome r = run(model, log);
  EXPECT_EQ(log.count("mount check"), 0);
  for (const panonav_can_status& s : r.statuses) {
    EXPECT_EQ(s.health & PANONAV_CAN_HEALTH_DEGRADED_MODEL, 0);
  }
}

TEST(PerceptionReport, StatsLineKeepsItsFieldsAndAddsTheDepthScale) {
  PipelineStats before, now;
  now.frames_captured = 300;
  now.faults = PANONAV_CAN_HEALTH_DEGRADED_MODEL;
  now.depth_scale = 0.769f;
  char line[Pipeline::kLineBytes];
  panonav::app::LatencyHistogram::Snapshot period;
  Pipeline::describe(now, before, 10.0, period, line);
  const std::string s = line;
  EXPECT_EQ(s.rfind("stats 10.0 s: 30.0 fps in", 0), 0u) << s;
  EXPECT_NE(s.find("fail-safe scans 0)"), std::string::npos) << s;
  EXPECT_NE(s.find("faults degraded"), std::string::npos) << s;
  EXPECT_NE(s.find(", depth scale 0.769"), std::string::npos) << s;
  now.depth_scale = std::nanf("");
  Pipeline::describe(now, before, 10.0, period, line);
  EXPECT_NE(std::string(line).find("depth scale none"), std::string::npos) << line;
}

}  // namespace
}  // namespace panonav_test
