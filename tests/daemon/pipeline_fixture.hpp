// SPDX-License-Identifier: Apache-2.0
// What the pipeline tests share: the tiny test model's engine, the scenes as camera frames,
// scans computed directly (preprocess + inference, no pipeline) to compare the sent ones with,
// and helpers to run a pipeline to its end.
#pragma once

#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <optional>
#include <thread>
#include <vector>

#include "app/perception.hpp"
#include "app/pipeline.hpp"
#include "camera/mock_camera.hpp"
#include "daemon/test_bus.hpp"
#include "daemon/test_scenes.hpp"
#include "panonav/can_scan_sender.hpp"
#include "panonav/engine.hpp"
#include "panonav/model.hpp"
#include "vision/preprocessor.hpp"

namespace panonav_test {

inline constexpr int kSceneW = 512, kSceneH = 256;
inline constexpr std::int64_t kFrameNs = 33'000'000;

// Fails the run at calls [first, last) with an inference error; otherwise passes through.
class FaultyInference : public panonav::app::SceneInference {
 public:
  FaultyInference(panonav::app::SceneInference& inner, int first, int last)
      : inner_(inner), first_(first), last_(last) {}
  panonav::Status run(const float* input, panonav::SectorScan& out) override {
    const int call = calls_++;
    if (call >= first_ && call < last_) return panonav::internal_error("injected");
    return inner_.run(input, out);
  }
  int input_width() const override { return inner_.input_width(); }
  int input_height() const override { return inner_.input_height(); }
  int sectors() const override { return inner_.sectors(); }
  panonav::app::PerceptionReport report() const override { return inner_.report(); }

 private:
  panonav::app::SceneInference& inner_;
  int first_, last_;
  int calls_ = 0;
};

class PipelineTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto model = panonav::Model::load(kTinyModel);
    ASSERT_TRUE(model.is_ok()) << model.status().to_string();
    model_ = std::make_unique<panonav::Model>(std::move(*model));
    auto engine = panonav::Engine::create(*model_, {});
    ASSERT_TRUE(engine.is_ok()) << engine.status().to_string();
    engine_ = std::make_unique<panonav::Engine>(std::move(*engine));
    auto p = panonav::app::Perception::create(*engine_, {});
    ASSERT_TRUE(p.is_ok()) << p.status().to_string();
    perception_.emplace(std::move(*p));
    for (int i = 0; i < kSceneCount; ++i) {
      rgb_.push_back(scene_rgb(i));
      ASSERT_EQ(rgb_.back().size(), static_cast<std::size_t>(kSceneW) * kSceneH * 3);
    }
  }

  static panonav::app::PipelineOptions options() {
    panonav::app::PipelineOptions o;
    o.lockstep = true;
    o.status_hz = 200;
    o.stats_period_s = 0;
    o.camera_timeout = std::chrono::milliseconds(30);
    o.tx_timeout = std::chrono::milliseconds(0);
    return o;
  }

  // Scene i's scan as the protocol carries it, computed without the pipeline.
  panonav_can_scan expected(int i) {
    panonav::vision::PreprocessOptions po;
    po.format = panonav::PixelFormat::kRgb24;
    po.width = kSceneW;
    po.height = kSceneH;
    po.target_width = perception_->input_width();
    po.target_height = perception_->input_height();
    auto pre = panonav::vision::Preprocessor::create(po);
    EXPECT_TRUE(pre.is_ok());
    std::vector<float> in(static_cast<std::size_t>(po.target_width) * po.target_height * 3);
    const std::vector<std::uint8_t>& rgb = rgb_[static_cast<std::size_t>(i)];
    EXPECT_TRUE(pre->process(rgb.data(), rgb.size(),
                             {in.data(), po.target_width, po.target_height,
                              static_cast<std::size_t>(po.target_width) * 3})
                    .is_ok());
    panonav::SectorScan scan;
    EXPECT_TRUE(perception_->run(in.data(), scan).is_ok());
    panonav_can_scan out{};
    EXPECT_TRUE(panonav::to_can_scan(scan, false, out).is_ok());
    return out;
  }

  // Runs until the camera's stream has ended and everything is sent, then stops.
  static void run_to_end(panonav::app::Pipeline& p,
                         std::chrono::seconds limit = std::chrono::seconds(60)) {
    ASSERT_TRUE(p.start().is_ok());
    const auto until = std::chrono::steady_clock::now() + limit;
    while (!p.finished() && std::chrono::steady_clock::now() < until) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    EXPECT_TRUE(p.finished()) << "the pipeline did not finish in time";
    EXPECT_TRUE(p.stop().is_ok());
  }

  static bool same_sectors(const panonav_can_scan& a, const panonav_can_scan& b) {
    if (a.header.count != b.header.count) return false;
    for (int k = 0; k < a.header.count; ++k) {
      if (a.sectors[k].range_cm != b.sectors[k].range_cm ||
          a.sectors[k].state != b.sectors[k].state) {
        return false;
      }
    }
    return true;
  }

  std::unique_ptr<panonav::Model> model_;
  std::unique_ptr<panonav::Engine> engine_;
  std::optional<panonav::app::Perception> perception_;
  std::vector<std::vector<std::uint8_t>> rgb_;
};

}  // namespace panonav_test
